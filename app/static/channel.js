// SCARA Lab: the hidden text inputs by which the page tells the server something
// (address.js: the tab's address; number_guard.js: a number field left with text), and the
// watch on the page that those scripts share. Loaded before them (app/server/serve.py).
//
// A channel is a viser text input whose label is the channel's name; it is kept out of
// sight, and the page types into it as a person would, so that viser sends the text.
window.scaraChannel = (() => {
  // The input of the channel labelled `name`, hidden (and kept so: React may rewrite the
  // style); null while its GUI is still arriving.
  function input(name) {
    for (const label of document.querySelectorAll("label")) {
      if (label.textContent.trim() !== name) continue;
      let row = label;
      while (row.parentElement && !row.querySelector("input")) row = row.parentElement;
      const box = row.parentElement || row;
      // Only when not yet so: a write of the same value is still a change of the page.
      if (!box.hidden) box.hidden = true;
      if (box.style.display !== "none") box.style.display = "none";
      if (box.getAttribute("aria-hidden") !== "true") box.setAttribute("aria-hidden", "true");
      return row.querySelector("input");
    }
    return null;
  }

  // Type `text` into an input as a person would (React reads the native setter's value).
  function type(field, text) {
    const setter = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    setter.call(field, text);
    field.dispatchEvent(new Event("input", { bubbles: true }));
  }

  // Call `callback` once a frame at most while the page changes (MutationObserver `options`
  // on the body, from the moment it exists).
  function watch(callback, options) {
    let pending = false;
    const observer = new MutationObserver(() => {
      if (pending) return;
      pending = true;
      requestAnimationFrame(() => {
        pending = false;
        callback();
      });
    });
    const start = () => observer.observe(document.body, options);
    if (document.body) start();
    else document.addEventListener("DOMContentLoaded", start);
  }

  return Object.freeze({ input, type, watch });
})();
