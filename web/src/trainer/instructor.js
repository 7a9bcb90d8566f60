// The Instructor tab (operators and admins; not rendered for an engineer): the
// live sessions, refreshed every 2 s while the tab is shown; one watched over its
// own read-only WebSocket (POST …/watch gives the ticket) with the same
// instruments and readouts as the pilot's (prefix "watch"); Freeze / Unfreeze
// (POST …/freeze {frozen}) and Reset to entry (POST …/reset, refused 409 before
// the spin's entry: the refusal is shown).
import { describeError } from '../ui/format.js';
import { createCockpit } from './cockpit.js';
import { onAnimationFrame } from './frame_loop.js';
import { sessionList } from './instructor_sessions.js';
import { openSessionSocket, streamUrl } from './session_socket.js';

const REFRESH_MS = 2000;

// The watched session's controls: freeze, reset, stop watching.
function watchActions(q, { api, watched, stop }) {
  const error = q('instructor-error');
  const act = async (what, path, body) => {
    error.textContent = '';
    try {
      await api.post(path, body);
    } catch (e) {
      error.textContent = describeError(what, e);
    }
  };
  q('instructor-freeze').addEventListener('click', () => {
    const w = watched();
    if (!w) return;
    const frozen = !(w.socket.frames.peek()?.frozen ?? false);
    act(`Session ${w.id} could not be ${frozen ? 'frozen' : 'unfrozen'}`, `/api/v1/trainer-sessions/${w.id}/freeze`, { frozen });
  });
  q('instructor-reset').addEventListener('click', () => {
    const w = watched();
    if (w) act(`Session ${w.id} could not be reset to its entry`, `/api/v1/trainer-sessions/${w.id}/reset`);
  });
  q('instructor-stop').addEventListener('click', stop);
}

export function mountInstructor(root, { api }) {
  root.append(document.getElementById('instructor-template').content.cloneNode(true));
  const q = (testid) => root.querySelector(`[data-testid=${testid}]`);
  const cockpit = createCockpit('watch');
  root.querySelector('[data-slot=watch-instruments]').append(cockpit.instruments);
  root.querySelector('[data-slot=watch-readouts]').append(cockpit.readouts);
  const box = q('instructor-watching');
  const title = q('instructor-watch-title');
  let w = null; // {id, socket, ended}

  function stop() {
    w?.socket.close();
    w = null;
    box.hidden = true;
    cockpit.reset();
  }

  async function watch(s) {
    stop();
    q('instructor-error').textContent = '';
    try {
      const [{ stream }, trainer] = await Promise.all([
        api.post(`/api/v1/trainer-sessions/${s.id}/watch`), api.get(`/api/v1/trainers/${s.trainer_id}`)]);
      cockpit.setTrainer(trainer.parameters);
      const me = { id: s.id, ended: false };
      // An ended session can be neither frozen nor reset.
      const over = (why) => {
        me.ended = true;
        title.textContent = `Session ${s.id} ${why}`;
        for (const b of ['instructor-freeze', 'instructor-reset']) q(b).disabled = true;
      };
      me.socket = openSessionSocket(streamUrl(location, stream), {
        onError: (m) => { q('instructor-error').textContent = `The server said: ${m.detail}`; },
        onEnd: (m) => over(`ended (${m.reason})`),
        onClose: (c) => { if (!c.ended && w === me) over(`: the connection closed (code ${c.code})`); },
      });
      for (const b of ['instructor-freeze', 'instructor-reset']) q(b).disabled = false;
      w = me;
      box.hidden = false;
      box.dataset.sessionId = String(s.id);
      title.textContent = `Watching session ${s.id}${s.pilot ? `, ${s.pilot.name ?? s.pilot} flying` : ''}`;
    } catch (e) {
      q('instructor-error').textContent = describeError(`Session ${s.id} cannot be watched`, e);
      box.hidden = false;
    }
  }

  const refresh = sessionList(q('instructor-sessions').tBodies[0], q('instructor-status'), { api, onWatch: watch, watchingId: () => w?.id });
  watchActions(q, { api, watched: () => w, stop });
  const panel = root.closest('.panel');
  setInterval(() => { if (!panel.hidden) refresh(); }, REFRESH_MS);
  addEventListener('hashchange', () => { if (!panel.hidden) refresh(); });
  refresh();
  onAnimationFrame(() => {
    if (panel.hidden) return; // the newest frame waits, conflated, until the tab is shown
    const frame = w?.socket.frames.take();
    if (!frame) return;
    cockpit.show(frame);
    const freeze = q('instructor-freeze');
    freeze.textContent = frame.frozen ? 'Unfreeze' : 'Freeze';
    freeze.dataset.frozen = String(Boolean(frame.frozen));
  });
}
