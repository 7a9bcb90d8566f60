// The simulations known to the page: their records, merged from answers and
// events, and their options in the sim-select; how a state is said.

export const FINISHED = new Set(['completed', 'failed', 'cancelled']);

const label = (s) => {
  const kind = s.metrics?.kind ?? s.kind;
  return `Simulation ${s.id}: ${s.state}${kind ? `, ${kind} spin` : ''}`;
};

export function describe(s) {
  if (s.state === 'failed') return `Simulation ${s.id} failed: ${s.error ?? 'no reason given'}`;
  if (s.state === 'completed') return `Simulation ${s.id} completed: ${s.rows} rows.`;
  if (s.state === 'cancelled') return `Simulation ${s.id} cancelled: ${s.rows} rows kept.`;
  return `Simulation ${s.id}: ${s.state}…`;
}

// The simulations known to the page, newest first in `select`: remember(s) merges
// what an answer or an event says of one and relabels its option.
export function simulationList(select) {
  const known = new Map(); // id → the latest record (state, metrics when read)
  return {
    get: (id) => known.get(id),
    remember(s) {
      const merged = { ...(known.get(s.id) ?? {}), ...s };
      known.set(s.id, merged);
      let option = [...select.options].find((o) => o.value === String(s.id));
      if (!option) {
        option = new Option('', s.id);
        const before = [...select.options].find((o) => Number(o.value) < s.id);
        select.add(option, before ?? null);
      }
      option.textContent = label(merged);
      return merged;
    },
  };
}
