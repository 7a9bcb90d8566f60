// The trainer form's choices as a POST /api/v1/trainer-sessions body, the checks
// made before anything is sent, and what a card item asks of the pilot: its
// flight's technique (the notes of its steps) and its expected response (the
// checks). No DOM here (unit-tested in node).

// A card's id as the API gives it: a stored card's number, or "generated".
const cardId = (text) => (/^\d+$/.test(text) ? Number(text) : text);

// The POST body from the form's texts, or the errors that keep it from being
// sent, each naming its request field as the server would. v: {trainer_id,
// card_id ('' for none), item, tanks (boolean), external_fuel_lb, seed}.
export function sessionRequest(v) {
  const errors = [];
  const body = {};
  if (!v.trainer_id) errors.push({ field: 'trainer_id', detail: 'trainer_id: choose a trainer' });
  else body.trainer_id = Number(v.trainer_id);
  if (v.card_id) {
    if (!v.item) errors.push({ field: 'card.item', detail: 'card.item: choose the item to practise' });
    body.card = { card_id: cardId(v.card_id), item: v.item };
  }
  const seed = String(v.seed ?? '').trim();
  if (seed !== '') {
    const s = Number(seed);
    if (!Number.isInteger(s) || s < 0) errors.push({ field: 'seed', detail: 'seed: a whole number, 0 or more' });
    body.seed = s;
  }
  const fuelText = String(v.external_fuel_lb ?? '').trim();
  const fuel = fuelText === '' ? 0 : Number(fuelText);
  if (!Number.isFinite(fuel) || fuel < 0) {
    errors.push({ field: 'loading.external_fuel_lb', detail: 'loading.external_fuel_lb: pounds, 0 or more' });
  } else if (fuel > 0 && !v.tanks) {
    errors.push({ field: 'loading.external_fuel_lb', detail: 'loading.external_fuel_lb: external fuel needs the tanks' });
  }
  body.loading = { tanks: Boolean(v.tanks), external_fuel_lb: fuel };
  return { body, errors };
}

// A check's expected range as the card gives it.
export function expectedText(c) {
  if (c.equals !== undefined && c.equals !== null) return `= ${c.equals}`;
  const has = (x) => x !== undefined && x !== null;
  if (has(c.min) && has(c.max)) return `${c.min} to ${c.max}`;
  if (has(c.min)) return `≥ ${c.min}`;
  return has(c.max) ? `≤ ${c.max}` : 'any';
}

// What a card's item asks: {item, flight (its name), start, loading, technique
// (its flight's steps' notes, in order), checks, sameFlight (the other items flown
// on that flight, which the session's verdict checks too)}; null for no such item.
export function itemBrief(card, itemId) {
  const item = card?.items?.find((it) => String(it.id) === String(itemId));
  if (!item) return null;
  const flight = card.flights?.[item.flight] ?? {};
  return {
    item,
    flight: item.flight,
    start: flight.start ?? {},
    loading: flight.loading ?? {},
    technique: (flight.steps ?? []).map((s) => s.note).filter((n) => typeof n === 'string' && n !== ''),
    checks: item.checks ?? [],
    sameFlight: card.items.filter((it) => it.flight === item.flight && it !== item).map((it) => String(it.id)),
  };
}

// An item's label in the item select.
export const itemLabel = (it) => `${it.id}: ${it.test_item}`;
