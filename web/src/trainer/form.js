// The Trainer tab's start form (any role): the trainer (GET /trainers), a card
// stored with it and the item to practise (GET /trainers/{id}/cards), the
// loading (the item's flight's by default) and the seed. The item's brief is
// shown as it is chosen. Sent through onStart(body, choice) (request.js builds
// and checks the body); refusals, the form's or the server's, at their fields.
import { placeError, clearErrors } from '../ui/form_errors.js';
import { submitChecked } from '../ui/form_submit.js';
import { describeError } from '../ui/format.js';
import { showBrief } from './brief.js';
import { itemBrief, itemLabel, sessionRequest } from './request.js';

const option = (label, value) => new Option(label, value);

// The choice the form stands for: {parameters (the trainer's), card (JSON), brief}.
function choiceOf(state, f) {
  const card = state.cards.find((c) => String(c.id) === f['card.card_id'].value)?.card ?? null;
  return { parameters: state.parameters, card, brief: card ? itemBrief(card, f['card.item'].value) : null };
}

// The item's flight's loading in the fields (the session's default too).
function fillLoading(f, brief) {
  f['loading.tanks'].checked = Boolean(brief?.loading?.tanks);
  f['loading.external_fuel_lb'].value = String(brief?.loading?.external_fuel_lb ?? 0);
}

function fillItems(f, state) {
  const card = state.cards.find((c) => String(c.id) === f['card.card_id'].value)?.card;
  f['card.item'].replaceChildren(...(card?.items ?? []).filter((it) => it.id !== undefined)
    .map((it) => option(itemLabel(it), String(it.id))));
  f['card.item'].disabled = !card;
}

export function mountTrainerForm(slot, { api, briefBox, onStart }) {
  slot.append(document.getElementById('trainer-form-template').content.cloneNode(true));
  const form = slot.querySelector('form');
  const f = form.elements;
  const state = { parameters: null, cards: [] };

  const itemChanged = () => {
    const { brief } = choiceOf(state, f);
    showBrief(briefBox, brief);
    fillLoading(f, brief);
  };
  const cardChanged = () => {
    fillItems(f, state);
    itemChanged();
  };

  async function trainerChanged() {
    clearErrors(form);
    const id = f.trainer_id.value;
    state.parameters = null;
    state.cards = [];
    f['card.card_id'].replaceChildren(option('none: free flight from Table A1\'s start', ''));
    if (id) {
      try {
        const [trainer, { cards }] = await Promise.all([api.get(`/api/v1/trainers/${id}`), api.get(`/api/v1/trainers/${id}/cards`)]);
        state.parameters = trainer.parameters ?? null;
        state.cards = cards;
        for (const c of cards) f['card.card_id'].add(option(c.name, String(c.id)));
        // A trainer with cards is flown on one: its first card is chosen.
        if (cards.length) f['card.card_id'].value = String(cards[0].id);
      } catch (e) {
        placeError(form, { field: 'trainer_id', detail: describeError(`Trainer ${id} could not be read`, e) });
      }
    }
    cardChanged();
  }

  f.trainer_id.addEventListener('change', trainerChanged);
  f['card.card_id'].addEventListener('change', cardChanged);
  f['card.item'].addEventListener('change', itemChanged);
  const loaded = api.get('/api/v1/trainers').then(({ trainers }) => {
    for (const t of trainers) f.trainer_id.add(option(t.name, String(t.id)));
    if (trainers.length === 0) placeError(form, { field: 'trainer_id', detail: 'No trainers yet: an operator loads one (POST /api/v1/trainers).' });
    return trainerChanged();
  }).catch((e) => placeError(form, { field: 'trainer_id', detail: describeError('The trainers could not be listed', e) }));

  form.addEventListener('submit', (e) => {
    e.preventDefault();
    submitChecked(form, form.querySelector('[data-testid=trainer-start]'), {
      check: () => sessionRequest({
        trainer_id: f.trainer_id.value, card_id: f['card.card_id'].value, item: f['card.item'].value,
        tanks: f['loading.tanks'].checked, external_fuel_lb: f['loading.external_fuel_lb'].value, seed: f.seed.value,
      }),
      send: (body) => onStart(body, choiceOf(state, f)),
    });
  });
  return { form, loaded };
}
