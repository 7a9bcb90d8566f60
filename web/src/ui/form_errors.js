// A form's errors, the page's own checks and the server's problems alike, shown
// next to the control they are about (the contract's field-error, aria-invalid
// and aria-describedby), or in the form's own [role=alert] line.

// Shows an error next to the form control it is about: the control whose name is
// the longest leading part of the problem's field ("matrix.alpha_deg[3]" goes to
// name="matrix.alpha_deg"; data-field names a non-input place, like a summary).
// Anything else goes to the form's own [role=alert] line.
export function placeError(form, error) {
  const field = error.field ?? '';
  let best = null;
  for (const el of form.querySelectorAll('[name], [data-field]')) {
    const name = el.getAttribute('name') ?? el.dataset.field;
    const covers = field === name || field.startsWith(`${name}.`) || field.startsWith(`${name}[`);
    if (covers && (!best || name.length > best.name.length)) best = { el, name };
  }
  const message = error.detail ?? error.message;
  if (!best) {
    form.querySelector('[role=alert]').textContent = message;
    return;
  }
  const holder = best.el.closest('.field') ?? best.el.parentElement;
  let line = holder.querySelector(':scope > .field-error');
  if (!line) {
    line = document.createElement('p');
    line.className = 'field-error';
    line.dataset.testid = 'field-error';
    line.id = `${best.el.id || best.name.replace(/\W/g, '-')}-error`;
    line.dataset.errorFor = best.name;
    holder.append(line);
  }
  line.textContent = message;
  if (best.el.matches('input, select, textarea')) {
    best.el.setAttribute('aria-invalid', 'true');
    best.el.setAttribute('aria-describedby', line.id);
  }
}

export function clearErrors(form) {
  for (const line of form.querySelectorAll('.field-error')) line.remove();
  for (const el of form.querySelectorAll('[aria-invalid]')) {
    el.removeAttribute('aria-invalid');
    el.removeAttribute('aria-describedby');
  }
  for (const alert of form.querySelectorAll('[role=alert]')) alert.textContent = '';
}
