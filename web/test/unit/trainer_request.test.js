// The trainer form's request and a card item's brief: the body the API takes, the
// refusals made before sending, the technique and the expected response.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';
import { expectedText, itemBrief, sessionRequest } from '../../src/trainer/request.js';

const card = JSON.parse(readFileSync(new URL('../../../data/cards/ta4j-table-a2.json', import.meta.url), 'utf8'));

test('a card item, its loading and a seed make the body of POST /api/v1/trainer-sessions', () => {
  const { body, errors } = sessionRequest({
    trainer_id: '1', card_id: '2', item: '3', tanks: true, external_fuel_lb: '3000', seed: '7',
  });
  assert.deepEqual(errors, []);
  assert.deepEqual(body, {
    trainer_id: 1, card: { card_id: 2, item: '3' }, seed: 7, loading: { tanks: true, external_fuel_lb: 3000 },
  });
});

test('a generated trainer\'s own card keeps its id "generated"; no card sends none', () => {
  assert.deepEqual(sessionRequest({ trainer_id: '4', card_id: 'generated', item: '1', tanks: false, external_fuel_lb: '', seed: '' }).body,
    { trainer_id: 4, card: { card_id: 'generated', item: '1' }, loading: { tanks: false, external_fuel_lb: 0 } });
  const none = sessionRequest({ trainer_id: '4', card_id: '', item: '', tanks: false, external_fuel_lb: '0', seed: '1' }).body;
  assert.equal(none.card, undefined);
});

test('refused before sending: no trainer, a card without an item, a bad seed, fuel without tanks', () => {
  const fields = (v) => sessionRequest(v).errors.map((e) => e.field);
  const ok = { trainer_id: '1', card_id: '2', item: '3', tanks: true, external_fuel_lb: '3000', seed: '1' };
  assert.deepEqual(fields({ ...ok, trainer_id: '' }), ['trainer_id']);
  assert.deepEqual(fields({ ...ok, item: '' }), ['card.item']);
  assert.deepEqual(fields({ ...ok, seed: '-1' }), ['seed']);
  assert.deepEqual(fields({ ...ok, seed: '1.5' }), ['seed']);
  assert.deepEqual(fields({ ...ok, tanks: false }), ['loading.external_fuel_lb']);
  assert.deepEqual(fields({ ...ok, external_fuel_lb: '-5' }), ['loading.external_fuel_lb']);
});

test('item 3\'s brief: its flight\'s technique in step order, its check, the items flown with it', () => {
  const b = itemBrief(card, '3');
  assert.equal(b.flight, 'classic-right');
  assert.equal(b.item.test_item, 'Optimum recovery technique');
  assert.equal(b.technique.length, card.flights['classic-right'].steps.length);
  assert.match(b.technique[0], /decelerate with aft stick/);
  assert.match(b.technique[1], /full right rudder/);
  assert.match(b.technique[4], /full left \(anti-spin\) rudder/);
  assert.deepEqual(b.checks, [{ quantity: 'turns_to_recover', max: 1.5 }]);
  assert.deepEqual(b.loading, { tanks: true, external_fuel_lb: 3000 });
  assert.deepEqual(b.sameFlight, ['1', '1 (after the roll)', '2', '3 (attitude)', '3 (dive)']);
  assert.equal(itemBrief(card, 'none'), null);
});

test('an expected range reads as the card gives it', () => {
  assert.equal(expectedText({ min: 1.5, max: 2.5 }), '1.5 to 2.5');
  assert.equal(expectedText({ max: 1.5 }), '≤ 1.5');
  assert.equal(expectedText({ min: 29.99, max: null }), '≥ 29.99');
  assert.equal(expectedText({ equals: 'none' }), '= none');
});
