// SCARA Lab: an arrow key pressed on a slider moves the slider, and only the slider.
//
// viser's keyboard camera controls (the hold-event package, in viser's CameraControls)
// listen to every keydown on the document and skip only text inputs: an ArrowRight on a
// slider's thumb also turned the 3-D view a little, and that camera animation was drawn
// (a few frames of software WebGL) and sent to the server on every step. React's own
// handlers (the slider's) run on the page's root, before the document: a listener here,
// registered before viser's bundle starts, stops the key at the document for those.
// Elsewhere (the 3-D view, the page) the keys still move the camera.
(() => {
  const OWN_KEYS = "[role=slider], [role=tab], [role=radio], [role=option], [role=listbox]";
  document.addEventListener("keydown", (event) => {
    const target = event.target;
    if (target instanceof Element && target.closest(OWN_KEYS)) {
      event.stopImmediatePropagation();
    }
  });
})();
