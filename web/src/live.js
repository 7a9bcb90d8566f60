// Keeping up with the event stream: a fetch-and-redraw that runs at most once at a
// time (requests arriving meanwhile make one more run after it, not one each), and
// the record of how long each event-driven redraw took.

export function coalesced(task) {
  let running = false;
  let again = false;
  async function loop() {
    running = true;
    do {
      again = false;
      try {
        await task();
      } catch (e) {
        // A task shows its own API errors; anything else is a bug, and must not
        // leave the queue stuck as running.
        console.error(e);
      }
    } while (again);
    running = false;
  }
  return () => {
    if (running) again = true;
    else loop();
  };
}

// window.__rotary.redraws: {event, ms} per redraw an event caused, ms from the
// event's arrival in the page (`at`, performance.now()) to the end of the redraw
// of every figure it changed.
export function recordRedraw(event, at) {
  const ms = performance.now() - at;
  window.__rotary ??= {};
  window.__rotary.redraws ??= [];
  window.__rotary.redraws.push({ event, ms });
}
