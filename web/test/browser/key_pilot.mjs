// The browser tests' scripted pilot of the Trainer tab: it flies with the
// keyboard only (page.keyboard.down/up held for timed stretches, the cockpit's
// key rates of src/trainer/controls.js), closed-loop on what the page shows —
// the readouts' data-value and the pilot's own controls (cockpit-command) — as
// the server's scripted pilot (analysis/trainer/trainer_flight.cpp) flies the
// card's techniques on the state: hold_level's integrating stick toward γ̇ = −γ/3 s
// and pull_out's PI loop on the load factor, held back from the stall.
// src/trainer/controls.js's RATES: a held key moves its control this much a second.
export const RATES = { stick_longitudinal: 1, stick_lateral: 1, rudder: 2, trim_deg: 2 };
// [key lowering the control, key raising it] (controls.js's KEYS, as Playwright names them).
const KEYS = {
  stick_longitudinal: ['ArrowUp', 'ArrowDown'],
  stick_lateral: ['ArrowLeft', 'ArrowRight'],
  rudder: ['z', 'x'],
  trim_deg: ['[', ']'],
};

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));

// The readouts (prefix "cockpit" or "watch") as numbers, booleans and the
// phase, and the pilot's controls: one evaluate, read at one animation frame.
export async function readCockpit(p, prefix = 'cockpit') {
  return p.evaluate((pre) => {
    const out = {};
    for (const dd of document.querySelectorAll(`[data-testid^="${pre}-"][data-member]`)) {
      const v = dd.dataset.value;
      out[dd.dataset.member] = v === '' || v === undefined ? null
        : v === 'true' || v === 'false' ? v === 'true' : Number.isNaN(Number(v)) ? v : Number(v);
    }
    const c = document.querySelector(`[data-testid="${pre}-command"]`)?.dataset;
    if (c?.stickLongitudinal !== undefined) {
      out.command = { stick_longitudinal: Number(c.stickLongitudinal), stick_lateral: Number(c.stickLateral),
        rudder: Number(c.rudder), trim_deg: Number(c.trimDeg) };
    }
    return out;
  }, prefix);
}

export function keyPilot(p) {
  // Holds the key that moves `control` by `delta` for as long as that takes.
  async function nudge(control, delta) {
    if (Math.abs(delta) < 1e-4) return;
    const key = KEYS[control][delta > 0 ? 1 : 0];
    await p.keyboard.down(key);
    await sleep((Math.abs(delta) / RATES[control]) * 1000);
    await p.keyboard.up(key);
  }

  // Several controls moved at once, each by its own key (a recovery is three at once).
  const nudgeAll = (deltas) => Promise.all(Object.entries(deltas).map(([c, d]) => nudge(c, d)));

  // Moves controls to targets within `tol`, correcting from what the page says.
  async function setControls(targets, tol = 0.01) {
    for (let i = 0; i < 6; i += 1) {
      const { command } = await readCockpit(p);
      const deltas = Object.fromEntries(Object.entries(targets).map(([c, t]) => [c, t - command[c]])
        .filter(([, d]) => Math.abs(d) > tol));
      if (!Object.keys(deltas).length) return command;
      await nudgeAll(deltas);
    }
    throw new Error(`the controls did not reach ${JSON.stringify(targets)}: ${JSON.stringify((await readCockpit(p)).command)}`);
  }

  // A loop on the controls, at most `stepMs` of key a turn each: laws[control](s,
  // dt, last) gives the position wanted; until(s) ends it. The session's time
  // (t_s) is the loop's clock: frozen frames (dt 0) change nothing.
  async function controlLoop(laws, until, { stepMs = 60, timeoutS = 60 } = {}) {
    let last = await readCockpit(p);
    const deadline = Date.now() + timeoutS * 1000;
    for (;;) {
      const s = await readCockpit(p);
      if (until(s)) return s;
      if (Date.now() > deadline) throw new Error(`the control loop did not end in ${timeoutS} s: ${JSON.stringify(s)}`);
      const dt = s.t_s - last.t_s;
      if (!(dt > 0)) {
        await sleep(stepMs / 2);
        continue;
      }
      const deltas = {};
      for (const [control, law] of Object.entries(laws)) {
        const want = clamp(law(s, dt, last), -1, 1);
        const d = clamp(want - s.command[control], -stepMs / 1000, stepMs / 1000) * RATES[control];
        if (Math.abs(d) > 0.002) deltas[control] = d;
      }
      if (process.env.TRAINER_PILOT_LOG) {
        console.log(`# ${s.t_s.toFixed(2)} ${s.phase} n=${s.load_factor.toFixed(2)} aoa=${s.aoa_units.toFixed(1)} θ=${s.pitch_deg.toFixed(1)} ` +
          `φ=${s.bank_deg.toFixed(1)} ias=${s.ias_kt.toFixed(0)} stick=${s.command.stick_longitudinal.toFixed(3)} ${JSON.stringify(deltas)}`);
      }
      last = s;
      if (Object.keys(deltas).length) await nudgeAll(deltas);
      else await sleep(stepMs / 2);
    }
  }

  const rateOf = (s, last, member, dt) => (s[member] - last[member]) / dt;
  // γ = θ − α cos φ (the AOA indicator reads α in units: a degree a unit on the TA-4J).
  const gamma = (s) => s.pitch_deg - s.aoa_units * Math.cos((s.bank_deg * Math.PI) / 180);
  // Wings level by the lateral stick (the jet model rolls at 120°/s a full stick):
  // the stick against the bank and its rate, within a third of travel.
  const wingsLevel = (s, dt, last) => clamp(-0.02 * s.bank_deg - 0.004 * rateOf(s, last, 'bank_deg', dt), -0.3, 0.3);

  // hold_level: stick += 0.3(−γ/3 − γ̇)Δt, from where the stick is; wings level.
  async function holdLevel(until, opts) {
    let integral = (await readCockpit(p)).command.stick_longitudinal;
    return controlLoop({
      stick_longitudinal: (s, dt, last) => {
        const rate = (gamma(s) - gamma(last)) / dt;
        integral = clamp(integral + 0.3 * (-gamma(s) / 3 - rate) * dt, -1, 1);
        return integral;
      },
      stick_lateral: wingsLevel,
    }, until, opts);
  }

  // pull_out, as the keys can fly it. The scripted pilot's stick (∫e dt + 0.5 e,
  // e = min(n_cmd − n, (20 − AOA)/2)) jumps at once; the keys move it at 1 a
  // second, and that lag turned its loop into a stall-and-unload oscillation on
  // the lightly damped short period. So the keys move the stick at a rate: the
  // smaller of Kg·(n_cmd − n) − Kdg·ṅ and Ka·(AOA_max − AOA) − Kda·AOȦ a second —
  // at the hand-over (θ ≈ −70°, ~160 KIAS, where the wing stalls before 2 g) up
  // to AOA_max units, then the load factor as the speed builds — wings level.
  // Until θ ≥ 0.
  async function pullOut(g, { aoaMax = 19, kg = 0.4, kdg = 0.15, ka = 0.05, kda = 0.02, ...opts } = {}) {
    return controlLoop({
      stick_longitudinal: (s, dt, last) => {
        const byG = kg * (g - s.load_factor) - kdg * rateOf(s, last, 'load_factor', dt);
        const byAoa = ka * (aoaMax - s.aoa_units) - kda * rateOf(s, last, 'aoa_units', dt);
        return s.command.stick_longitudinal + clamp(Math.min(byG, byAoa), -1, 1) * dt;
      },
      stick_lateral: wingsLevel,
    }, (s) => s.pitch_deg >= 0, opts);
  }

  // Waits (reading the page every `ms`) until until(state) holds.
  async function waitUntil(what, until, { ms = 100, timeoutS = 60 } = {}) {
    const deadline = Date.now() + timeoutS * 1000;
    for (;;) {
      const s = await readCockpit(p);
      if (until(s)) return s;
      if (Date.now() > deadline) throw new Error(`timed out after ${timeoutS} s waiting for ${what}: ${JSON.stringify(s)}`);
      await sleep(ms);
    }
  }

  return { nudge, nudgeAll, setControls, holdLevel, pullOut, waitUntil, center: () => p.keyboard.press(' '), read: () => readCockpit(p) };
}

/** The Appendix's entry: 1 g wings level decelerating to 20-21 units, full right rudder, stick slowly full aft. */
export async function flyEntry(pilot, { lateral = null } = {}) {
  await pilot.holdLevel((s) => s.phase === 'normal' && s.aoa_units >= 20.5, { timeoutS: 45 });
  await pilot.nudge('rudder', 1.1); // 0.55 s of X: full right rudder (it stops at 1)
  await new Promise((r) => setTimeout(r, 500));
  // "Slowly": a tenth of travel at a time.
  for (let i = 0; i < 12; i += 1) {
    const { command } = await pilot.read();
    if (command.stick_longitudinal >= 1) break;
    await pilot.nudge('stick_longitudinal', Math.min(0.1, 1.0001 - command.stick_longitudinal));
    await new Promise((r) => setTimeout(r, 60));
  }
  if (lateral !== null) {
    await new Promise((r) => setTimeout(r, 1000));
    await pilot.setControls({ stick_lateral: lateral }, 0.008);
  }
  return pilot.read();
}

