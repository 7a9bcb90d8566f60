// The keyboard as the cockpit's controls (controls.js's KEYS): a key held moves
// its control from the moment it goes down to the moment it comes up. Keys act
// only while `active()` (the Trainer tab shown and a session flying) and the
// focus is on the cockpit (or on nothing): the arrows then do not scroll the
// page, and everywhere else — a select, a field, the other tabs — they keep
// their own use. A key let go always counts, wherever the focus went.
import { CENTER_KEY, KEYS } from './controls.js';

// controls(): the flight's controls.js state (null between flights).
export function bindKeyboard({ cockpit, active, controls }) {
  const focusedHere = () => document.activeElement === cockpit || document.activeElement === document.body;
  const now = () => performance.now();

  function down(e) {
    const c = controls();
    if (!c || !active() || !focusedHere() || e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.code === CENTER_KEY) {
      e.preventDefault();
      c.center(now());
      return;
    }
    const binding = KEYS[e.code];
    if (!binding) return;
    e.preventDefault();
    c.hold(e.code, ...binding, now());
  }

  function up(e) {
    const c = controls();
    if (c && KEYS[e.code]) c.release(e.code, now());
  }

  // Keys held when the window or the cockpit loses the focus would never see
  // their keyup: they are let go then.
  const letGo = () => controls()?.releaseAll(now());
  document.addEventListener('keydown', down);
  document.addEventListener('keyup', up);
  addEventListener('blur', letGo);
  cockpit.addEventListener('blur', letGo);
  return () => {
    document.removeEventListener('keydown', down);
    document.removeEventListener('keyup', up);
    removeEventListener('blur', letGo);
    cockpit.removeEventListener('blur', letGo);
  };
}
