// The mass-case editor: prefilled from a stored mass case of the aircraft; an edit
// asks for an inline prediction 300 ms after the last keystroke (a burst of typing
// is one request), "back to stored" returns to the stored prediction.
import { MASS_CASE_INPUTS, massCaseBody } from '../transforms.js';
import { el } from '../ui/dom.js';

const debounceMs = 300;
const labels = {
  'mc-mass-kg': 'mass (kg)',
  'mc-ixx': 'Ixx (kg·m²)',
  'mc-iyy': 'Iyy (kg·m²)',
  'mc-izz': 'Izz (kg·m²)',
  'mc-ixz': 'Ixz (kg·m², reported, not used)',
  'mc-cg-x': 'cg x (fraction of c̄)',
  'mc-altitude-m': 'altitude (m)',
};

// test id → input, in MASS_CASE_INPUTS' order (fill() relies on it).
const numberInputs = () =>
  new Map(
    MASS_CASE_INPUTS.map(([testid]) => [
      testid,
      el('input', { 'data-testid': testid, type: 'number', step: 'any', inputmode: 'decimal' }),
    ]),
  );

// One input at most is marked: the one the last refusal named.
function markInvalid(inputs, testid) {
  for (const [id, input] of inputs) {
    if (id === testid) input.setAttribute('aria-invalid', 'true');
    else input.removeAttribute('aria-invalid');
  }
}

function fill(inputs, mc) {
  const values = [mc.mass_kg, mc.ixx_kg_m2, mc.iyy_kg_m2, mc.izz_kg_m2, mc.ixz_kg_m2, mc.cg_x_frac_chord, mc.altitude_m];
  [...inputs.values()].forEach((input, i) => {
    input.value = String(values[i]);
  });
  markInvalid(inputs, null);
}

const inputTexts = (inputs) => Object.fromEntries([...inputs].map(([id, input]) => [id, input.value]));

function editorForm({ inputs, select, status, back, message }) {
  return el(
    'form',
    { class: 'dv-mass-case', 'data-testid': 'mass-case-editor', onsubmit: (e) => e.preventDefault() },
    el('div', { class: 'dv-row' }, el('label', {}, 'stored mass case ', select), status, back),
    el(
      'div',
      { class: 'dv-inputs' },
      ...[...inputs].map(([testid, input]) => el('label', {}, labels[testid], input)),
    ),
    message,
  );
}

// onEdit(body) for an inline prediction, onStored() to go back, onSelect(id) for
// another stored mass case.
export function createMassCaseEditor({ onEdit, onStored, onSelect }) {
  const inputs = numberInputs();
  const select = el('select', { 'data-testid': 'mc-select' });
  const status = el('output', { 'data-testid': 'mass-case-status', class: 'dv-status' }, 'stored');
  const message = el('p', { 'data-testid': 'mass-case-message', class: 'dv-message', role: 'status' });
  const back = el('button', { type: 'button', 'data-testid': 'mc-back-to-stored', disabled: true }, 'back to stored');
  const root = editorForm({ inputs, select, status, back, message });

  let cases = [];
  let timer = null;

  const chosen = () => cases.find((c) => String(c.id) === select.value);

  function predictEdited() {
    const { body, error } = massCaseBody(`${chosen()?.name ?? 'mass case'} (edited)`, inputTexts(inputs));
    if (error) {
      markInvalid(inputs, error.input);
      message.textContent = `Not predicted: ${error.message}.`;
      return;
    }
    markInvalid(inputs, null);
    onEdit(body);
  }

  function edited() {
    clearTimeout(timer);
    timer = setTimeout(predictEdited, debounceMs);
  }

  for (const input of inputs.values()) input.addEventListener('input', edited);
  back.addEventListener('click', () => {
    clearTimeout(timer);
    if (chosen()) fill(inputs, chosen());
    onStored();
  });
  select.addEventListener('change', () => {
    clearTimeout(timer);
    fill(inputs, chosen());
    onSelect(Number(select.value));
  });

  return {
    root,
    // The aircraft's stored mass cases, `id` chosen; the inputs show it.
    setMassCases(list, id) {
      clearTimeout(timer);
      cases = list;
      select.replaceChildren(...list.map((c) => el('option', { value: c.id }, `${c.name} (id ${c.id})`)));
      select.value = String(id);
      if (chosen()) fill(inputs, chosen());
      message.textContent = list.length ? '' : 'The aircraft has no mass case: nothing can be predicted.';
    },
    setStatus(s) {
      status.textContent = s;
      back.disabled = s !== 'inline';
    },
    setMessage(text, testid = null) {
      message.textContent = text;
      markInvalid(inputs, testid);
    },
  };
}
