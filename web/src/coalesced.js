// Keeping up with the event stream: a fetch-and-redraw that runs at most once at a
// time (requests arriving meanwhile make one more run after it, not one each).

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
