// The few DOM helpers the panels share.

// el('div', {class: 'x', 'data-testid': 'y'}, child, 'text', ...)
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v == null || v === false) continue;
    if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v === true ? '' : String(v));
  }
  e.append(...children.filter((c) => c != null));
  return e;
}

// Replaces a select's options (only when they changed: a redraw must not reset a
// select the user has open) and chooses `chosen` if offered, else keeps the
// current choice if still offered, else the first. Returns the value chosen.
export function setOptions(select, options, chosen) {
  const same =
    select.options.length === options.length &&
    options.every((o, i) => select.options[i].value === String(o.value) && select.options[i].text === o.label);
  if (select.multiple) {
    const before = new Set([...select.selectedOptions].map((o) => o.value));
    if (!same) select.replaceChildren(...options.map((o) => el('option', { value: o.value }, o.label)));
    for (const o of select.options) o.selected = before.has(o.value);
    return [...select.selectedOptions].map((o) => o.value);
  }
  const before = select.value;
  if (!same) select.replaceChildren(...options.map((o) => el('option', { value: o.value }, o.label)));
  const values = options.map((o) => String(o.value));
  if (chosen != null && values.includes(String(chosen))) select.value = String(chosen);
  else if (values.includes(before)) select.value = before;
  else if (values.length) select.value = values[0];
  return select.value;
}
