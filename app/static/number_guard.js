// SCARA Lab: a number field left with text that is not a number ("abc", which the field
// empties) gets its last value back, and the tab shows the guard's notice, as for a value
// out of range (app/gui/session.py reads the label sent on the hidden text input
// "scara-lab-invalid"; it only ever names one of the tab's own fields).
(() => {
  const CHANNEL = "scara-lab-invalid";
  const { input: channelInput, type, watch } = window.scaraChannel;
  const NUMBER = /^\s*[-+\u2212]?(\d+([.,]\d*)?|[.,]\d+)(e[-+]?\d+)?\s*$/i;
  const last = new WeakMap(); // the value each field had when it got the focus
  let told = 0;

  const isNumberField = (el) =>
    el instanceof HTMLInputElement && el.classList.contains("mantine-NumberInput-input");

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
    const channel = channelInput(CHANNEL);
    const label = labelOf(input);
    if (channel && label) type(channel, `${label.slice(0, 80)}#${++told}`);
  }

  // Keep the channel out of sight from the moment it arrives (React may rewrite its style).
  watch(() => channelInput(CHANNEL), { subtree: true, childList: true });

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
