// Figs. 2–7 of seed 000 from a prediction's curves, for the right spin, the left
// or both, with the α pickers of Figs. 2 and 4.
import {
  curveAlphas,
  directionsOf,
  equilibriumPlot,
  fig2Plot,
  fig3Plot,
  fig4Plot,
} from '../transforms.js';
import { createChart } from './chart.js';
import { OMEGA_AXIS as OMEGA } from './axes.js';
import { anglePicker } from './pickers.js';
import { el } from '../ui/dom.js';
import { deg, fmt } from '../ui/format.js';

const ALPHA = 'α (deg)';
const BETA = 'β (deg)';

const empty = { fig2: [], fig3: [], fig4: [], equilibria: [] };
const NO_PREDICTION = { modes: [], curves: { right: empty, left: empty } };

export function createSpinFigures() {
  const direction = el(
    'select',
    { 'data-testid': 'spin-direction' },
    el('option', { value: 'both' }, 'both'),
    el('option', { value: 'right' }, 'right (Ω̄ > 0)'),
    el('option', { value: 'left' }, 'left (Ω̄ < 0)'),
  );
  const fig = {
    2: createChart({ testid: 'fig-2', title: 'Fig. 2', xLabel: OMEGA, yLabel: 'Cm about the cg' }),
    3: createChart({ testid: 'fig-3', title: 'Fig. 3', xLabel: ALPHA, yLabel: OMEGA, legend: false }),
    4: createChart({ testid: 'fig-4', title: 'Fig. 4', xLabel: BETA, yLabel: 'Cl' }),
    5: createChart({ testid: 'fig-5', title: 'Fig. 5', xLabel: ALPHA, yLabel: 'β eq (deg)' }),
    6: createChart({ testid: 'fig-6', title: 'Fig. 6', xLabel: ALPHA, yLabel: 'Ω̄ eq = Ωb/2V (non-dim.)' }),
    7: createChart({ testid: 'fig-7', title: 'Fig. 7', xLabel: ALPHA, yLabel: 'Cn about the cg' }),
  };
  const alpha2 = anglePicker('fig2-alpha', 'α');
  const alpha4 = anglePicker('fig4-alpha', 'α');
  fig[2].controls.append(alpha2.label);
  fig[4].controls.append(alpha4.label);
  fig[3].setTitle('Fig. 3 — Ω̄ for pitch equilibrium vs α, one curve per β');
  fig[5].setTitle('Fig. 5 — β for pitch and roll equilibrium vs α');
  fig[6].setTitle('Fig. 6 — Ω̄ for pitch and roll equilibrium vs α');
  fig[7].setTitle('Fig. 7 — Cn aerodynamic and inertial vs α: ■ stable modes, ○ unstable equilibria');
  fig[5].setNote('■ stable mode, ○ unstable equilibrium, at their α.');
  fig[6].setNote('■ stable mode, ○ unstable equilibrium, at their α.');

  const root = el(
    'div',
    { class: 'dv-spin' },
    el('div', { class: 'dv-row' }, el('label', {}, 'Spin direction ', direction)),
    el('div', { class: 'dv-grid' }, ...Object.values(fig).map((f) => f.root)),
  );

  let prediction = NO_PREDICTION;

  // Figs. 2 and 4 look first at the α of the first stable mode shown, as the
  // paper's figures look around the spin.
  function spinAlpha(dirs) {
    return prediction.modes.find((m) => m.stable && dirs.includes(m.direction))?.alpha_deg;
  }

  function betaNote(dirs, a) {
    const f = dirs.map((d) => prediction.curves[d].fig2.find((c) => c.alpha_deg === a)).find(Boolean);
    return f ? ` (β ${fmt(f.beta_deg, 1)}°)` : '';
  }

  // Redraws all six; resolves when every chart has drawn.
  function draw() {
    const dirs = directionsOf(direction.value);
    const a2 = alpha2.choose(curveAlphas(prediction, dirs, 'fig2'), spinAlpha(dirs));
    const a4 = alpha4.choose(curveAlphas(prediction, dirs, 'fig4'), spinAlpha(dirs));
    fig[2].setTitle(`Fig. 2 — Cm aerodynamic and inertial vs Ω̄ at α ${deg(a2)}${betaNote(dirs, a2)}`);
    fig[4].setTitle(`Fig. 4 — Cl aerodynamic and inertial vs β at α ${deg(a4)}, on the pitch equilibrium`);
    const betas = [...new Set(dirs.flatMap((d) => prediction.curves[d].fig3.map((f) => f.beta_deg)))];
    fig[3].setNote(
      betas.length
        ? `β from ${Math.min(...betas)}° (blue) to ${Math.max(...betas)}° (red)` +
            (dirs.length > 1 ? '; left spins dashed.' : '.')
        : 'No pitch equilibrium found yet.',
    );
    return Promise.all([
      fig[2].update(fig2Plot(prediction, dirs, a2)),
      fig[3].update(fig3Plot(prediction, dirs)),
      fig[4].update(fig4Plot(prediction, dirs, a4)),
      ...[5, 6, 7].map((n) => fig[n].update(equilibriumPlot(prediction, dirs, prediction.modes, n))),
    ]);
  }

  for (const s of [direction, alpha2.select, alpha4.select]) s.addEventListener('change', draw);

  return {
    root,
    show(p) {
      prediction = p ?? NO_PREDICTION;
      return draw();
    },
  };
}
