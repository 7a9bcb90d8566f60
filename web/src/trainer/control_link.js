// Between the cockpit's controls (controls.js) and the session: control frames
// sent only when the controls changed, at most one per call of flush() (one per
// animation frame), each with the next `seq`; nothing before the first state
// frame, whose controls the cockpit takes (the server starts the stick where 1 g
// wings level needs it, and sending the page's neutral stick first would throw
// that away). Later state frames give the controls again only when the server
// changed them itself — an instructor's reset to the spin's entry: nothing held,
// no pad axis moved, and every control frame sent already applied (control_seq).
// No DOM here (unit-tested in node).
import { sameControls } from './controls.js';

// send(message) → whether it went.
export function controlLink(controls, send) {
  let sent = null;
  let seq = 0;
  let synced = false;

  return {
    get synced() {
      return synced;
    },
    get seq() {
      return seq;
    },
    // A state frame; true when it is the first, which starts the flight.
    frame(frame, padMoved = false) {
      if (!frame.controls) return false;
      const applied = seq === 0 || frame.control_seq === seq;
      if (synced && (controls.holding() || padMoved || !applied || sameControls(frame.controls, sent))) return false;
      controls.set(frame.controls);
      sent = controls.values();
      const first = !synced;
      synced = true;
      return first;
    },
    // A gamepad's poll (gamepad_panel.js: {moved, trim}); whether an axis moved.
    pad(pad, now) {
      if (!pad || !synced) return false;
      controls.set(pad.moved);
      if (pad.trim !== 0) controls.hold('gamepad-trim', 'trim_deg', pad.trim, now);
      else controls.release('gamepad-trim', now);
      return Object.keys(pad.moved).length > 0;
    },
    // The control frame of the controls now, if they changed since the last one
    // sent; the values sent, or null.
    flush() {
      if (!synced) return null;
      const v = controls.values();
      if (sameControls(v, sent) || !send({ ...v, seq: seq + 1 })) return null;
      seq += 1;
      sent = v;
      return v;
    },
  };
}
