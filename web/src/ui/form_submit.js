// A start form's submission, the same for runs and simulations: the page's own
// checks first, each refusal at its field and the first of them focused; else
// the request, its button disabled until answered, and a refusal from the server
// placed and focused the same way.
import { clearErrors, placeError } from './form_errors.js';

const focusFirstError = (form) => form.querySelector('[aria-invalid=true]')?.focus();

// check() → {body, errors} (errors: [{field, detail}]); send(body) posts it and
// shows what was queued.
export async function submitChecked(form, button, { check, send }) {
  clearErrors(form);
  const { body, errors } = check();
  for (const err of errors) placeError(form, err);
  if (errors.length) {
    focusFirstError(form);
    return;
  }
  button.disabled = true;
  try {
    await send(body);
  } catch (err) {
    placeError(form, err);
    focusFirstError(form);
  } finally {
    button.disabled = false;
  }
}
