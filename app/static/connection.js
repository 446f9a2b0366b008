// SCARA Lab: the page's connection to the server.
//
// - An address with a fragment (/#abc) connects. viser builds its websocket address from
//   the page's, fragment included, and a websocket URL may not have one (the browser
//   throws a SyntaxError and viser retries forever). The app keeps its state in the query
//   (?q=…), never in the fragment, so the fragment is dropped from the address before
//   viser's bundle reads it.
// - While the connection is lost (the server restarting its GUI process, a network cut),
//   the page says so ("reconnecting…") until viser connects again. viser's websocket
//   lives in a web worker; what the page can see is viser's own status line, "Connected"
//   in the control panel's title, which it watches.
(() => {
  if (window.location.hash || window.location.href.endsWith("#")) {
    history.replaceState(history.state, "", window.location.pathname + window.location.search);
  }
  const TEXTS = /*SCARA_CONNECTION_TEXTS*/ { fr: "reconnexion…", en: "reconnecting…" };
  const CONNECTED = "Connected";
  const GRACE_MS = 800; // a reload or a quick reconnect needs no banner
  let status = null; // viser's status element, once found
  let seen = false; // it said "Connected" once: another text is then a lost connection
  let lostAt = 0;

  function lang() {
    const asked = new URLSearchParams(window.location.search).get("lang");
    return asked === "en" ? "en" : "fr";
  }

  function banner(show) {
    let box = document.querySelector('[data-testid="connection-lost"]');
    if (!show) {
      if (box) box.remove();
      return;
    }
    if (box || !document.body) return;
    box = document.createElement("div");
    box.setAttribute("data-testid", "connection-lost");
    box.setAttribute("role", "status");
    box.textContent = TEXTS[lang()];
    box.style.cssText =
      "position:fixed;top:0;left:0;right:0;z-index:100000;padding:6px 12px;" +
      "background:#b45309;color:#fff;font:600 14px system-ui,sans-serif;text-align:center";
    document.body.appendChild(box);
  }

  function findStatus() {
    // viser's title shows "Connected" or "Connecting…"; the element is kept while React
    // changes its text, so the search (a walk of the page's text) is rare.
    const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
    for (let node = walker.nextNode(); node; node = walker.nextNode()) {
      const text = node.nodeValue.trim();
      if (text === CONNECTED || text.startsWith("Connecting")) return node.parentElement;
    }
    return null;
  }

  function check() {
    if (!document.body) return;
    if (!status || !status.isConnected) status = findStatus();
    const connected = status !== null && status.textContent.trim() === CONNECTED;
    if (connected) {
      seen = true;
      lostAt = 0;
      banner(false);
    } else if (seen) {
      const now = Date.now();
      if (!lostAt) lostAt = now;
      if (now - lostAt >= GRACE_MS) banner(true);
    }
  }

  setInterval(check, 400);
})();
