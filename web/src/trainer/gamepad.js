// A gamepad or joystick as the cockpit's controls (the Gamepad API, polled each
// animation frame): which axes and buttons are which, the deadzone, and which
// inputs moved since the last poll. No DOM here (unit-tested in node).

// The standard gamepad layout: left stick X (axis 0) the lateral stick, left
// stick Y (axis 1) the longitudinal stick — pushed up reads −1, which is forward
// stick (nose down) as on an aircraft —, right stick X (axis 2; 3 for pads
// whose twist or pedals come there) the rudder, shoulder buttons 4 and 5 trim
// down and up.
export const DEFAULT_MAPPING = { lateral: 0, longitudinal: 1, rudder: 2, trimDown: 4, trimUp: 5, deadzone: 0.05 };

// A resting stick reads a few hundredths off centre: that is nought.
const deadzoned = (x, dz) => (Number.isFinite(x) && Math.abs(x) >= dz ? Math.max(-1, Math.min(1, x)) : 0);

const pressed = (b) => Boolean(b && (b.pressed || b.value > 0.5));

// The first connected pad of navigator.getGamepads()'s list (it has holes).
export function firstPad(pads) {
  for (const pad of pads ?? []) if (pad && pad.connected !== false) return pad;
  return null;
}

// A pad's inputs as controls: {axes: {stick_lateral, stick_longitudinal, rudder},
// trim: −1 | 0 | 1 (a trim button held), raw: its axis values as read}.
export function readPad(pad, mapping = DEFAULT_MAPPING) {
  const axis = (i) => deadzoned(pad.axes?.[i], mapping.deadzone);
  const trim = (pressed(pad.buttons?.[mapping.trimUp]) ? 1 : 0) - (pressed(pad.buttons?.[mapping.trimDown]) ? 1 : 0);
  return {
    axes: {
      stick_lateral: axis(mapping.lateral),
      stick_longitudinal: axis(mapping.longitudinal),
      rudder: axis(mapping.rudder),
    },
    trim,
    raw: [...(pad.axes ?? [])],
  };
}

// The axes that moved since the last poll, which then take their controls: a pad
// left alone does not hold the controls against the keyboard, and one that is
// moved takes them at once. On the first poll an axis counts as moved unless it
// rests at nought (a pad plugged in does not centre a stick the keys have set).
export function padFollower(epsilon = 1e-3) {
  let last = null;
  return (axes) => {
    const moved = {};
    for (const [name, v] of Object.entries(axes)) {
      const before = last?.[name];
      if (before === undefined ? v !== 0 : Math.abs(v - before) > epsilon) moved[name] = v;
    }
    last = { ...axes };
    return moved;
  };
}

// The mapping in words, for the page.
export function describeMapping(m = DEFAULT_MAPPING) {
  return `axis ${m.lateral} → lateral stick (+ right), axis ${m.longitudinal} → longitudinal stick ` +
    `(up = forward), axis ${m.rudder} → rudder (+ right); button ${m.trimDown} / ${m.trimUp} → trim − / +; ` +
    `deadzone ${m.deadzone}`;
}
