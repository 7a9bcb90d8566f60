// The component build-up at the shown dataset's control setting: each base
// configuration's total and what each component adds to its base (W = BW − B, …),
// one coefficient against Ω̄ at one α and β.
import { buildupPlot, conditionAlphas, conditionBetas } from '../transforms.js';
import { createChart } from './chart.js';
import { OMEGA_AXIS, inWindAxes } from './axes.js';
import { coefficientPickers } from './pickers.js';
import { deg, describeError } from '../ui/format.js';
import { coalesced } from '../coalesced.js';

// Shorter than the coefficient figure's: the plot is as tall and the label longer.
const axis = (c) => `${c} and Δ${c} (${inWindAxes(c) ? 'wind axes' : 'body axes, MRC'})`;

function members(buildup) {
  return buildup.control_settings
    .flatMap((s) => s.configurations)
    .map((m) => (m.adds ? `${m.name} = base + ${m.adds}` : `${m.name} (base)`))
    .join('; ');
}

// The build-up (megabytes for a full aircraft) is read again when a run of the
// aircraft ends, after the run's last predictions have been drawn.
const afterRunMs = 3000;

export function createBuildupFigure({ api }) {
  const chart = createChart({ testid: 'fig-buildup', title: 'Component build-up', xLabel: OMEGA_AXIS, yLabel: axis('Cn') });
  const { coef, alpha, beta, labels } = coefficientPickers(
    { coefTestid: 'buildup-coef', alphaTestid: 'buildup-alpha', betaTestid: 'buildup-beta' },
  );
  chart.controls.append(...labels);

  let buildup = null;
  let preferredAlpha = null;

  function draw() {
    const conditions = buildup?.conditions ?? [];
    const a = alpha.choose(conditionAlphas(conditions), preferredAlpha);
    const b = beta.choose(conditionBetas(conditions, a), 0);
    const c = coef.value;
    chart.setTitle(`Component build-up of ${c} vs Ω̄ at α ${deg(a)}, β ${deg(b)}`);
    if (buildup) {
      chart.setNote(
        `${members(buildup) || 'no configurations'}. ${buildup.conditions_exported} conditions common to them, ` +
          `${buildup.conditions_left_out} left out (not measured on every configuration).`,
      );
    }
    const plot = buildup ? buildupPlot(buildup, c, a, b) : { series: [{ label: 'Ω̄' }], data: [[]], bars: [] };
    return chart.update({ ...plot, yLabel: axis(c) });
  }

  for (const s of [coef, alpha.select, beta.select]) s.addEventListener('change', draw);

  // The dataset shown: the build-up is of its aircraft, at its control setting.
  let dataset = null;
  const fetchBuildup = coalesced(async () => {
    const d = dataset;
    if (!d) return;
    const k = d.controls;
    try {
      const b = await api.get(
        `/api/v1/aircraft/${d.aircraft_id}/buildup?format=json&de_deg=${k.de_deg}&da_deg=${k.da_deg}&dr_deg=${k.dr_deg}`,
      );
      if (d !== dataset) return;
      buildup = b;
      await draw();
    } catch (e) {
      if (d === dataset) chart.setNote(describeError(`The build-up of aircraft ${d.aircraft_id} could not be read`, e));
    }
  });
  let timer = null;

  return {
    root: chart.root,
    load(d) {
      dataset = d;
      fetchBuildup();
    },
    loadAfterRun() {
      clearTimeout(timer);
      timer = setTimeout(fetchBuildup, afterRunMs);
    },
    // The α to look at until the user picks one (the spin's, once predicted).
    hintAlpha(alphaDeg) {
      if (alphaDeg == null) return;
      preferredAlpha = alphaDeg;
      draw();
    },
  };
}
