// The pilot's controls as the cockpit holds them: stick, rudder and trim, moved
// by held keys at a stated rate and set by a gamepad's axes. No DOM here
// (unit-tested in node): the keyboard and the gamepad (keyboard.js, gamepad.js)
// call in with the time of each event, so that a key held for 0.2 s moves its
// control by exactly 0.2 s of its rate even when it is pressed and released
// between two animation frames.

// Rates of a held key, per second: the stick 1 (neutral to full in 1 s, as slowly
// as the entry's "stick slowly full aft" asks), the rudder 2 (pedals are pushed,
// full in half a second as the card's ramps), the trim 2 deg (a trim switch's run).
export const RATES = { stick_longitudinal: 1, stick_lateral: 1, rudder: 2, trim_deg: 2 };

// Keys (KeyboardEvent.code, the key's place whatever the layout) → [control, sense].
// Up is forward stick (nose down, toward −1), Down aft (+1), as a pilot pushes;
// Z/X left/right rudder, [ and ] trim down/up.
export const KEYS = {
  ArrowUp: ['stick_longitudinal', -1],
  ArrowDown: ['stick_longitudinal', 1],
  ArrowLeft: ['stick_lateral', -1],
  ArrowRight: ['stick_lateral', 1],
  KeyZ: ['rudder', -1],
  KeyX: ['rudder', 1],
  BracketLeft: ['trim_deg', -1],
  BracketRight: ['trim_deg', 1],
};

export const CENTER_KEY = 'Space';

export const CONTROL_NAMES = ['stick_longitudinal', 'stick_lateral', 'rudder', 'trim_deg'];

const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

// trim: the trainer's trim travel (gearing trim_min_deg … trim_max_deg).
export function createControls({ trimMin = -4, trimMax = 10 } = {}) {
  const values = { stick_longitudinal: 0, stick_lateral: 0, rudder: 0, trim_deg: 0 };
  const held = new Map(); // source (a key code, a gamepad button) → {control, sense, since}
  const limits = (name) => (name === 'trim_deg' ? [trimMin, trimMax] : [-1, 1]);
  const put = (name, v) => {
    const [lo, hi] = limits(name);
    values[name] = clamp(v, lo, hi);
  };

  // Every held source moves its control from the time it was last counted to t.
  function advance(t) {
    for (const h of held.values()) {
      if (t > h.since) put(h.control, values[h.control] + h.sense * RATES[h.control] * ((t - h.since) / 1000));
      h.since = Math.max(h.since, t);
    }
  }

  return {
    // t: milliseconds (performance.now()'s clock). A source already held stays as it was.
    hold(source, control, sense, t) {
      advance(t);
      if (!held.has(source)) held.set(source, { control, sense, since: t });
    },
    release(source, t) {
      advance(t);
      held.delete(source);
    },
    releaseAll(t) {
      advance(t);
      held.clear();
    },
    isHeld: (source) => held.has(source),
    holding: () => held.size > 0,
    advance,
    // Stick and rudder to neutral; the trim stays where it is.
    center(t) {
      advance(t);
      values.stick_longitudinal = 0;
      values.stick_lateral = 0;
      values.rudder = 0;
    },
    // Sets the named controls (a gamepad's axes, the server's controls), clamped.
    set(partial) {
      for (const name of CONTROL_NAMES) if (Number.isFinite(partial[name])) put(name, partial[name]);
    },
    values: () => ({ ...values }),
  };
}

// Whether two control sets differ (a control frame is sent only when they do).
export function sameControls(a, b) {
  return a !== null && b !== null && CONTROL_NAMES.every((n) => a[n] === b[n]);
}
