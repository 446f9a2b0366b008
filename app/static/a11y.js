// SCARA Lab: what a keyboard or a screen reader needs and viser 1.1.1's page does not give.
//
// The words come from the server, in the tab's language: the page's level-1 heading
// (app/html/render.py, title_html) carries them as JSON in data-scara-a11y (content/ui.toml,
// keys a11y_*). Nothing here reads what a user typed; the one thing told to the server is
// motion=reduced, in the address (address.js sends the address).
//
// - Names: viser's sliders (Mantine) have an empty aria-label and their number box no label;
//   each gets its label spoken with its unit ("θ1 (°)" -> "θ1 in degrees"), and so do the
//   number and text fields. Icon buttons (viser's settings, a notice's close) get a name,
//   viser's logo an alt text; the part buttons say which part is open (aria-pressed).
// - Keyboard: viser's folder headers are clickable divs; each becomes a button (Tab, then
//   Enter or Space), with aria-expanded. A formula box that scrolls sideways is focusable
//   (the arrow keys then scroll it); its name comes from the server (aria-label). It shows
//   a shade at the edge where more of it lies (sighted readers, a phone with no scrollbar).
// - Screen reader: one main landmark (viser's root), the page's language and title; the pose
//   readout and the singularity status, in a polite live region, at most once a second
//   (not every step of a drag), and as the text alternative of the 3-D view; a verdict of
//   "check my answer" at once.
// - prefers-reduced-motion: the address gets motion=reduced, and the server plays nothing
//   by itself (app/values/address.py).
(() => {
  const SECOND_MS = 1000;
  const TYPED_MS = 300;
  const FOLDER_HEADER = ".mantine-Paper-root > .mantine-Paper-root:first-child";
  const SCROLL_BOX = 'div[style*="overflow-x: auto"], div[style*="overflow-x:auto"]';
  let words = null;
  let region = null;
  let lastAnnounced = "";
  let announceAt = 0;
  let announceTimer = null;

  function readWords() {
    const el = document.querySelector("[data-scara-a11y]");
    if (!el) return null;
    try {
      return JSON.parse(el.getAttribute("data-scara-a11y"));
    } catch (e) {
      return null;
    }
  }

  // Only write an attribute that differs: a write is a change of the page (and React's).
  function set(el, name, value) {
    if (el.getAttribute(name) !== value) el.setAttribute(name, value);
  }

  // "θ1 (°)" -> "θ1 in degrees"; a label without a known unit is kept as it is.
  function spoken(label) {
    const match = /^(.*\S)\s*\(([^()]+)\)\s*$/.exec(label);
    if (!match) return label;
    const unit = words.units[match[2].trim()];
    return unit ? `${match[1]} ${unit}` : label;
  }

  // A control's label and its fields share a row (viser's label points at the slider's root,
  // or at an id its text field does not have): every field of the row gets the label's name.
  function nameControls() {
    for (const label of document.querySelectorAll("label")) {
      const row = label.closest(".mantine-Flex-root");
      if (!row) continue;
      const name = spoken(label.textContent.trim());
      const thumbs = row.querySelectorAll("[role=slider]");
      thumbs.forEach((thumb) => set(thumb, "aria-label", name));
      const fields = [...row.querySelectorAll("input:not([type=hidden]), textarea")];
      fields.forEach((field, i) => {
        const several = fields.length > 1 && thumbs.length === 0;
        set(field, "aria-label", several ? `${name}, ${words.axes[i] || i + 1}` : name);
      });
    }
    for (const button of document.querySelectorAll("button")) {
      if (button.textContent.trim() || button.hasAttribute("aria-label")) continue;
      if (button.querySelector(".tabler-icon-adjustments")) set(button, "aria-label", words.settings);
      else if (button.matches(".mantine-CloseButton-root")) set(button, "aria-label", words.close);
    }
    for (const img of document.querySelectorAll("img:not([alt])")) {
      set(img, "alt", img.closest('a[title*="Viser"]') ? "Viser" : "");
    }
  }

  function partButtons() {
    const readout = document.querySelector("[data-scara-url]");
    const url = readout ? readout.getAttribute("data-scara-url") || "" : "";
    const open = new URLSearchParams(url.replace(/^\?/, "")).get("tab") || "1";
    for (const button of document.querySelectorAll("button")) {
      const part = words.parts[button.textContent.trim()];
      if (part) set(button, "aria-pressed", String(part === open));
    }
  }

  function folders() {
    for (const header of document.querySelectorAll(FOLDER_HEADER)) {
      if (header.style.cursor !== "pointer") continue;
      // A part's own folder is opened by its part button (a second button of the same
      // name would only fold it).
      if (words.parts[header.textContent.trim()]) continue;
      const body = header.nextElementSibling;
      set(header, "role", "button");
      set(header, "tabindex", "0");
      set(header, "aria-expanded", String(!(body && body.getAttribute("aria-hidden") === "true")));
    }
  }

  // A box scrolls when its formula is wider than the panel: that changes with its content
  // (a pass after the change) and with its own width (the panel resized, a font loaded).
  function fitBox(box) {
    const style = getComputedStyle(box);
    const across = box.scrollWidth > box.clientWidth;
    const down = style.overflowY !== "hidden" && box.scrollHeight > box.clientHeight;
    // The shaded edges of a box that scrolls sideways (app/html/style.py, scroll_cue_css):
    // a phone shows no scrollbar at rest, and a cut column would read as the whole matrix.
    box.classList.toggle("scara-scrolls", box.scrollWidth > box.clientWidth + 1);
    if (across || down) {
      set(box, "tabindex", "0");
      if (!box.hasAttribute("aria-label")) {
        set(box, "role", "group");
        set(box, "aria-label", words.formula);
      }
    } else if (box.getAttribute("tabindex") === "0" && box !== document.activeElement) {
      box.removeAttribute("tabindex");
    }
  }

  const watched = new WeakSet();
  const resized = new ResizeObserver((entries) => {
    if (words) entries.forEach((entry) => fitBox(entry.target));
  });

  function scrollBoxes() {
    for (const box of document.querySelectorAll(SCROLL_BOX)) {
      fitBox(box);
      if (!watched.has(box)) {
        watched.add(box);
        resized.observe(box);
      }
    }
  }

  function landmarks() {
    const root = document.getElementById("root");
    if (root) set(root, "role", "main");
    if (document.documentElement.lang !== words.lang) document.documentElement.lang = words.lang;
    if (document.title !== words.title) document.title = words.title;
    if (!region) {
      region = document.createElement("div");
      region.className = "scara-sr-only";
      region.setAttribute("role", "status");
      region.setAttribute("aria-live", "polite");
      region.setAttribute("data-testid", "a11y-live");
      document.body.appendChild(region);
    }
  }

  // The pose and the singularity status in words (what the 3-D view shows).
  function summary() {
    const q = document.querySelector('[data-testid="readout-q"]');
    if (!q) return "";
    const e = document.querySelector('[data-testid="readout-E"]');
    const s = document.querySelector('[data-testid="singularity"]');
    const level = s ? words.singularity[s.getAttribute("data-level")] || "" : "";
    return [q.textContent, e ? e.textContent : "", level].filter(Boolean).join(". ");
  }

  function announce() {
    announceTimer = null;
    const text = summary();
    if (!text || text === lastAnnounced) return;
    const wait = announceAt - performance.now();
    if (wait > 0) {
      announceTimer = setTimeout(announce, wait);
      return;
    }
    lastAnnounced = text;
    announceAt = performance.now() + SECOND_MS;
    region.textContent = text;
    const canvas = document.querySelector("canvas[data-engine]");
    if (canvas) {
      set(canvas, "role", "img");
      set(canvas, "aria-label", `${words.scene}: ${text}`);
    }
  }

  // A new verdict of "check my answer" is said at once (its box is written anew each time).
  const verdicts = new WeakSet();
  function sayVerdicts() {
    for (const verdict of document.querySelectorAll('[data-testid="check-verdict"]')) {
      if (verdicts.has(verdict)) continue;
      verdicts.add(verdict);
      region.textContent = verdict.textContent;
    }
  }

  function pass() {
    const found = readWords();
    if (!found) return;
    words = found;
    landmarks();
    nameControls();
    partButtons();
    folders();
    scrollBoxes();
    sayVerdicts();
    if (!announceTimer) announce();
  }

  // The button right below a text field ("Check", "Log in"), which Enter in the field presses.
  function buttonAfter(field) {
    const row = field.closest(".mantine-Flex-root");
    const next = row && row.parentElement && row.parentElement.nextElementSibling;
    return next ? next.querySelector(":scope > button") : null;
  }

  // Enter or Space on a folder header opens or closes it, as a click does; Enter in a text
  // field presses the button below it. The key goes no further (viser's camera keys listen
  // to the document).
  document.addEventListener(
    "keydown",
    (event) => {
      const target = event.target;
      if (!(target instanceof Element)) return;
      let press = null;
      if (target.matches(`${FOLDER_HEADER}[role=button]`)) {
        if (event.key === "Enter" || event.key === " ") press = target;
      } else if (target.matches(".mantine-TextInput-input") && event.key === "Enter") {
        press = buttonAfter(target);
      }
      if (!press) return;
      event.preventDefault();
      event.stopImmediatePropagation();
      if (press === target) press.click();
      // viser sends what is typed a little later (throttled): the press waits for it.
      else setTimeout(() => press.click(), TYPED_MS);
      setTimeout(pass, 350); // a folder opened: its header's aria-expanded, its new fields
    },
    true,
  );
  document.addEventListener("click", () => setTimeout(pass, 350), true);

  // prefers-reduced-motion: the address says so (address.js sends it; the server then plays
  // nothing by itself).
  const motion = window.matchMedia && window.matchMedia("(prefers-reduced-motion: reduce)");
  const params = new URLSearchParams(window.location.search);
  if (motion && motion.matches && params.get("motion") !== "reduced") {
    params.set("motion", "reduced");
    window.history.replaceState(null, "", `${window.location.pathname}?${params}`);
  }

  let pending = false;
  const observer = new MutationObserver(() => {
    if (pending) return;
    pending = true;
    // At most a few passes a second, when the page is idle: a drag changes the panels at
    // every step, and a pass (a few ms on part 3) must not hold up the next step.
    setTimeout(() => {
      const run = () => {
        pending = false;
        pass();
      };
      if (window.requestIdleCallback) window.requestIdleCallback(run, { timeout: 1000 });
      else run();
    }, 150);
  });
  const start = () => {
    observer.observe(document.body, { subtree: true, childList: true, characterData: true });
    window.addEventListener("resize", () => pass());
  };
  if (document.body) start();
  else document.addEventListener("DOMContentLoaded", start);
  window.scaraLabA11y = { spoken: (label) => (words ? spoken(label) : label), summary, pass };
})();
