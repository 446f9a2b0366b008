// SCARA Lab: the page's address follows the tab's state, and a reloaded or reconnected
// tab starts from it (app/values/address.py reads and writes the address; app/gui/session.py).
//
// Server -> page: the server writes the state's address into the attribute
//   data-scara-url of the pose readout, and the tab's session id into data-scara-session;
//   this script copies the address to the address bar (history.replaceState: no reload,
//   no history entry).
// Page -> server: when a new session appears (a first load, or viser reconnecting after
//   a server restart), this script types the address it has into the text input labelled
//   "scara-lab-address" (kept out of sight), as a person would; the server reads it with
//   app.values.address.read (numbers only, clamped; never evaluated).
(() => {
  const CHANNEL = "scara-lab-address";
  const { input: channelInput, type: send, watch } = window.scaraChannel;
  let session = null; // the session we have told our address
  let waitUntil = 0; // after telling it, leave the address alone until it answers...
  let stale = null; // ...with another address than the one it had

  // The address without its quality=… (the page's own setting, not the tab's state).
  function withoutQuality(search) {
    const kept = search
      .replace(/^\?/, "")
      .split("&")
      .filter((part) => part && !part.startsWith("quality="));
    return kept.length ? `?${kept.join("&")}` : "";
  }

  function sync() {
    const readout = document.querySelector("[data-scara-url]");
    if (!readout) return;
    channelInput(CHANNEL); // keep the channel hidden
    const url = readout.getAttribute("data-scara-url") || "";
    const id = readout.getAttribute("data-scara-session");
    if (id !== session) {
      const input = channelInput(CHANNEL);
      if (!input) return; // its GUI is still arriving
      session = id;
      const query = withoutQuality(window.location.search);
      if (query.length > 1 && query !== url) {
        send(input, query.slice(0, 2048));
        waitUntil = performance.now() + 3000;
        stale = url;
        // If the server's answer is the address it had (a bad address corrected back to
        // it), no change of the page will call us again: look once the wait is over.
        setTimeout(sync, 3100);
        return;
      }
    }
    if (performance.now() < waitUntil && url === stale) {
      return; // our address is on its way to the server
    }
    waitUntil = 0;
    // The page's own settings stay in the address: the 3-D quality (render_quality.js) and
    // reduced motion (a11y.js).
    const here = new URLSearchParams(window.location.search);
    const quality = here.get("quality");
    let wanted = quality === "light" || quality === "full" ? `${url}&quality=${quality}` : url;
    if (here.get("motion") === "reduced") wanted += "&motion=reduced";
    if (url.startsWith("?") && wanted !== window.location.search) {
      window.history.replaceState(null, "", window.location.pathname + wanted);
    }
  }

  watch(sync, {
    subtree: true,
    childList: true,
    attributes: true,
    attributeFilter: ["data-scara-url"],
  });
})();
