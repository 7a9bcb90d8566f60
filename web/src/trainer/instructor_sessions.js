// The instructor's list of live sessions (GET /trainer-sessions: waiting and
// flying ones), one instructor-session row each with its state, phase and
// whether it is frozen, and a Watch button.
import { el } from '../ui/dom.js';
import { MISSING, fmt } from '../ui/format.js';

// rotaryd gives the pilot as {name, role}; a plain name is read too.
const pilotOf = (p) => (p && typeof p === 'object' ? `${p.name} (${p.role})` : p ?? MISSING);
const itemOf = (s) => (s.card ? `${s.card.item}${s.card.test_item ? `: ${s.card.test_item}` : ''}` : 'free flight');

function row(s, watching, onWatch) {
  const button = el('button', { type: 'button', 'data-testid': 'instructor-watch', onclick: () => onWatch(s) },
    watching ? 'Watching' : 'Watch');
  button.disabled = watching || s.state === 'ended';
  return el('tr', {
    'data-testid': 'instructor-session', 'data-session-id': s.id, 'data-state': s.state, 'data-phase': s.phase ?? '',
    'data-frozen': String(Boolean(s.frozen)),
  },
  el('td', {}, String(s.id)), el('td', {}, pilotOf(s.pilot)), el('td', {}, s.trainer_name ?? String(s.trainer_id)),
  el('td', {}, itemOf(s)), el('td', {}, s.state), el('td', {}, s.phase ?? MISSING), el('td', {}, fmt(s.t_s, 1)),
  el('td', {}, s.frozen ? 'frozen' : 'no'), el('td', {}, String(s.watchers ?? 0)), el('td', {}, button));
}

// tbody: the table's body; status: the line saying how the list stands.
export function sessionList(tbody, status, { api, onWatch, watchingId }) {
  let busy = false;
  return async function refresh() {
    if (busy) return;
    busy = true;
    try {
      const { sessions } = await api.get('/api/v1/trainer-sessions');
      tbody.replaceChildren(...sessions.map((s) => row(s, s.id === watchingId(), onWatch)));
      status.textContent = sessions.length ? `${sessions.length} live session${sessions.length === 1 ? '' : 's'}.`
        : 'No live sessions: a student starts one on the Trainer tab.';
    } catch (e) {
      status.textContent = `The sessions could not be listed: ${e.message}`;
    } finally {
      busy = false;
    }
  };
}
