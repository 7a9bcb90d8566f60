// The pilot's flight: the session started (POST /trainer-sessions), its
// WebSocket opened with the ticket, the controls sent as they change
// (control_link.js: at most one control frame per animation frame, `seq`
// counting up), the newest state frame drawn, and the end — the server's "end"
// message or the End button (POST …/end) — followed by the results.
import { describeError } from '../ui/format.js';
import { controlLink } from './control_link.js';
import { createControls } from './controls.js';
import { flightStatus } from './flight_status.js';
import { showControls } from './readouts.js';
import { openSessionSocket, streamUrl } from './session_socket.js';

// Why a session ended (the "end" message's reason), in words.
const REASONS = {
  closed: 'the pilot\'s connection closed', ended: 'it was ended', timeout: 'its 30 minutes were up',
  ground: 'it reached the ground', vanished: 'the pilot\'s browser stopped answering', shutdown: 'rotaryd shut down',
};

// ui: {status, phases, frameError, command, cockpitEl, endButton, formSlot}; results: results.js's.
export function createFlight({ api, cockpit, ui, results }) {
  const said = flightStatus(ui);
  let f = null; // the flight: {session, choice, controls, socket, link, ended}
  const setState = (state, why) => said.set(state, f?.session, why);

  async function finish(why) {
    if (!f || f.ended) return;
    f.ended = true;
    f.controls.releaseAll(performance.now());
    f.socket.close();
    setState('ended', why);
    await results.show(f.session.id, f.choice.card);
  }

  const open = (session) => openSessionSocket(streamUrl(location, session.stream), {
    onError: said.refused,
    onEnd: (m) => finish(`${REASONS[m.reason] ?? m.reason}${m.simulation_id != null ? `; kept as simulation ${m.simulation_id}` : ''}`),
    onClose: (c) => {
      if (!c.ended) finish(`the connection closed (code ${c.code}${c.reason ? `: ${c.reason}` : ''})`);
    },
  });

  // Each animation frame: the controls moved to now (and by the pad), the
  // newest state frame (if any came), a control frame if the controls changed,
  // and the cockpit redrawn if anything did.
  function tick(now, pad) {
    if (!f || f.ended) return;
    f.controls.advance(now);
    const padMoved = f.link.pad(pad, now);
    const frame = f.socket.frames.take();
    if (frame) {
      if (f.link.frame(frame, padMoved)) {
        setState('flying');
        ui.cockpitEl.focus();
      }
      said.notePhase(frame.phase);
    }
    const changed = f.link.flush() !== null;
    const v = f.link.synced ? f.controls.values() : null;
    if (frame || changed) cockpit.show(frame ?? cockpit.frame, v);
    if (v) showControls(ui.command, v);
  }

  return {
    tick,
    // Sends the POST; an error reaches the form (form_submit.js places it).
    async start(body, choice) {
      const session = await api.post('/api/v1/trainer-sessions', body);
      const g = choice.parameters?.gearing ?? {};
      results.clear();
      cockpit.setTrainer(choice.parameters);
      cockpit.reset();
      said.reset();
      const controls = createControls({ trimMin: g.trim_min_deg ?? -4, trimMax: g.trim_max_deg ?? 10 });
      f = { session, choice, controls, socket: null, link: null, ended: false };
      f.socket = open(session);
      f.link = controlLink(controls, (m) => f.socket.send(m));
      setState('starting');
    },
    async end() {
      if (!f || f.ended) return;
      const id = f.session.id;
      setState('ending');
      try {
        await api.post(`/api/v1/trainer-sessions/${id}/end`);
        await finish('it was ended');
      } catch (e) {
        if (!f.ended) setState('flying');
        said.failed(describeError(`Session ${id} could not be ended`, e));
      }
    },
    get controls() {
      return f && !f.ended ? f.controls : null;
    },
    get flying() {
      return Boolean(f && f.link?.synced && !f.ended);
    },
    idle: () => setState('idle'),
  };
}
