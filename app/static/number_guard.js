// SCARA Lab: a number field left with text that is not a number ("abc", which the field
// empties) gets its last value back, and the tab shows the guard's notice, as for a value
// out of range (app/gui/session.py reads the label sent on the hidden text input
// "scara-lab-invalid"; it only ever names one of the tab's own fields).
(() => {
  const CHANNEL = "scara-lab-invalid";
  const NUMBER = /^\s*[-+\u2212]?(\d+([.,]\d*)?|[.,]\d+)(e[-+]?\d+)?\s*$/i;
  const last = new WeakMap(); // the value each field had when it got the focus
  let told = 0;

  const isNumberField = (el) =>
    el instanceof HTMLInputElement && el.classList.contains("mantine-NumberInput-input");

  function channelInput() {
    for (const label of document.querySelectorAll("label")) {
      if (label.textContent.trim() !== CHANNEL) continue;
      let row = label;
      while (row.parentElement && !row.querySelector("input")) row = row.parentElement;
      const box = row.parentElement || row;
      if (!box.hidden) box.hidden = true;
      if (box.style.display !== "none") box.style.display = "none";
      return row.querySelector("input");
    }
    return null;
  }

  function type(input, text) {
    const setter = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    setter.call(input, text);
    input.dispatchEvent(new Event("input", { bubbles: true }));
  }

  // The label of a field: the <label> of its row (a slider's number box sits beside it).
  function labelOf(input) {
    let row = input;
    while (row && row !== document.body) {
      const label = row.querySelector("label");
      if (label && label.textContent.trim()) return label.textContent.trim();
      row = row.parentElement;
    }
    return "";
  }

  function check(input) {
    if (!isNumberField(input)) return;
    const value = input.value;
    if (NUMBER.test(value)) {
      last.set(input, value);
      return;
    }
    const previous = last.get(input);
    if (previous !== undefined && NUMBER.test(previous)) type(input, previous);
    const channel = channelInput();
    const label = labelOf(input);
    if (channel && label) type(channel, `${label.slice(0, 80)}#${++told}`);
  }

  // Keep the channel out of sight from the moment it arrives (React may rewrite its style).
  let pending = false;
  const observer = new MutationObserver(() => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      channelInput();
    });
  });
  const start = () => observer.observe(document.body, { subtree: true, childList: true });
  if (document.body) start();
  else document.addEventListener("DOMContentLoaded", start);

  document.addEventListener(
    "focusin",
    (event) => {
      if (isNumberField(event.target)) last.set(event.target, event.target.value);
    },
    true,
  );
  document.addEventListener("focusout", (event) => check(event.target), true);
  document.addEventListener(
    "keydown",
    (event) => {
      if (event.key === "Enter") check(event.target);
    },
    true,
  );
})();
