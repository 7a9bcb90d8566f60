// The standard rotary-balance presentation: one coefficient against Ω̄ at one α
// and β, with ±1σ bars where the points carry uncertainties, the shown dataset
// overlaid with others (other control settings or configurations).
import { coefficientPlot, conditionAlphas, conditionBetas } from '../transforms.js';
import { createChart } from './chart.js';
import { OMEGA_AXIS, inWindAxes } from './axes.js';
import { coefficientPickers } from './pickers.js';
import { el, setOptions } from '../ui/dom.js';
import { deg } from '../ui/format.js';

const coefficientAxis = (coef) => (inWindAxes(coef) ? `${coef} (wind axes)` : `${coef} (body axes, about the MRC)`);

export function createCoefficientFigure({ onOverlayChange }) {
  const chart = createChart({ testid: 'fig-coefficient', title: 'Coefficient vs Ω̄', xLabel: OMEGA_AXIS, yLabel: coefficientAxis('Cn') });
  const { coef, alpha, beta, labels } = coefficientPickers(
    { coefTestid: 'coef-select', alphaTestid: 'coef-alpha', betaTestid: 'coef-beta' },
  );
  const overlay = el('select', { 'data-testid': 'coef-overlay', multiple: true, size: 4 });
  chart.controls.append(...labels, el('label', { class: 'chart-overlay' }, 'overlay datasets ', overlay));

  let tables = [];
  let preferredAlpha = null;

  function draw() {
    const rows = tables.flatMap((t) => t.points);
    const a = alpha.choose(conditionAlphas(rows), preferredAlpha);
    const b = beta.choose(conditionBetas(rows, a), 0);
    const c = coef.value;
    chart.setTitle(`${c} vs Ω̄ at α ${deg(a)}, β ${deg(b)}`);
    const plot = coefficientPlot(tables, c, a, b);
    const bars = plot.bars.some(Boolean);
    chart.setNote(
      rows.length
        ? `Repeats at one Ω̄ averaged${bars ? '; bars ±1σ (CL, CD propagated from the body axes)' : '; no uncertainties recorded'}.`
        : 'No points yet.',
    );
    return chart.update({ ...plot, yLabel: coefficientAxis(c) });
  }

  for (const s of [coef, alpha.select, beta.select]) s.addEventListener('change', draw);
  // The view reads the overlays' tables it does not have yet, then redraws.
  overlay.addEventListener('change', onOverlayChange);

  return {
    root: chart.root,
    // Datasets that may be overlaid ({id, label}), all but the one shown.
    setOverlayChoices(choices) {
      setOptions(
        overlay,
        choices.map((d) => ({ value: d.id, label: d.label })),
      );
    },
    overlays: () => [...overlay.selectedOptions].map((o) => Number(o.value)),
    // tables: [{label, points}], the shown dataset first; alphaHint: where to look
    // first (the spin's α) until the user picks one.
    show(list, alphaHint) {
      tables = list;
      if (alphaHint != null) preferredAlpha = alphaHint;
      return draw();
    },
  };
}
