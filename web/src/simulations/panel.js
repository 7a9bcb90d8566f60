// The 6-DOF panel: start a simulation (engineers and admins; an operator sees the
// results only), follow it on `simulation` events, then its spin metrics, its
// time history against time and a spin test card checked against it.
// The parts: list.js (the simulations and the select), results.js (the one
// shown: tables.js, time_figures.js, the card check), form.js and request.js
// (the start form).
import { mountSimulationForm } from './form.js';
import { FINISHED, describe, simulationList } from './list.js';
import { resultsView, watchCardChecks } from './results.js';

export function mountSimulations(root, { api, events, role }) {
  const canStart = role === 'engineer' || role === 'admin';
  const q = (testid) => root.querySelector(`[data-testid=${testid}]`);
  const select = q('sim-select');
  const list = simulationList(select);
  const results = resultsView({ api, q, list, figuresSlot: root.querySelector('[data-slot=sim-figures]') });
  const { status } = results;
  let shown = null; // id whose results are on the page

  const showing = (id) => {
    shown = id;
    return results.show(id).catch((e) => {
      status.textContent = `Simulation ${id} could not be read: ${e.message}`;
    });
  };

  async function loadList() {
    try {
      const { simulations: all } = await api.get('/api/v1/simulations');
      for (const s of all) list.remember(s);
      if (shown === null && all.length > 0) await showing(all[0].id);
      else if (shown !== null && !FINISHED.has(list.get(shown)?.state)) await showing(shown);
      if (all.length === 0) status.textContent = 'No simulations yet.';
    } catch (e) {
      status.textContent = `The simulations could not be listed: ${e.message}`;
    }
  }

  select.addEventListener('change', () => showing(Number(select.value)));
  events.on('simulation', (e) => {
    list.remember(e);
    if (e.id === shown) {
      status.textContent = describe(list.get(e.id));
      if (FINISHED.has(e.state)) showing(e.id);
    }
  });
  events.on('open', loadList);
  loadList();
  watchCardChecks(api, q('sim-card-file'), q('sim-card-result'), () => shown);

  if (canStart) mountSimulationForm(root.querySelector('[data-slot=sim-form]'), { api, remember: list.remember, showing });
}
