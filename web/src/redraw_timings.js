// The browser benchmark's measure (test/browser/bench.mjs), in the test build only
// (main.js): window.__rotary.redraws gets {event, ms} per redraw an event caused,
// ms from the event's arrival in the page (`at`, performance.now()) to the end of
// the redraw of every figure it changed.

// Makes window.__rotary.redraws (empty) and returns record(event, at).
export function redrawTimings() {
  const redraws = [];
  window.__rotary = { redraws };
  return (event, at) => {
    redraws.push({ event, ms: performance.now() - at });
  };
}
