// What the chosen card item asks of the pilot, beside the cockpit: the test item
// and its control input, its flight's technique step by step (the notes of the
// flight's steps: the card's own words), the expected response (the item's checks
// with their ranges) and the other items the same flight is checked on.
import { el } from '../ui/dom.js';
import { expectedText } from './request.js';

function checksTable(checks) {
  const rows = checks.map((c) => el('tr', {
    'data-testid': 'brief-check', 'data-quantity': c.quantity, 'data-min': c.min ?? null, 'data-max': c.max ?? null,
    'data-equals': c.equals ?? null,
  }, el('td', {}, c.quantity), el('td', {}, expectedText(c))));
  return el('table', {}, el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, 'Quantity'), el('th', { scope: 'col' }, 'Expected'))),
    el('tbody', {}, ...rows));
}

// brief: request.js's itemBrief, or null for a flight without a card item.
export function showBrief(box, brief) {
  if (!brief) {
    box.replaceChildren(el('p', {}, 'Free flight from Table A1\'s start (150 KIAS, 30 000 ft, wings level, trim 0), ' +
      'clean: no card item, so no verdict.'));
    delete box.dataset.item;
    return;
  }
  const { item } = brief;
  box.dataset.item = String(item.id);
  const parts = [
    el('h3', {}, `Item ${item.id}: ${item.test_item}`),
    el('p', {}, `Phase checked: ${item.phase}. Control input: ${item.control_input ?? 'as the technique'}.`),
    el('h4', {}, `Technique (flight "${brief.flight}")`),
    el('ol', { class: 'technique' }, ...brief.technique.map((n) => el('li', { 'data-testid': 'brief-note' }, n))),
    el('h4', {}, 'Expected response'),
    checksTable(brief.checks),
  ];
  if (brief.sameFlight.length) {
    parts.push(el('p', {}, `The verdict also checks the items flown on this flight: ${brief.sameFlight.join(', ')}.`));
  }
  box.replaceChildren(...parts);
}
