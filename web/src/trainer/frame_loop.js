// One requestAnimationFrame loop for the tab's cockpits (the pilot's and an
// instructor's): each registered tick runs once per animation frame with the
// frame's time (performance.now()'s clock), and the loop stops when none is left.
const ticks = new Set();
let running = false;

function frame(now) {
  for (const tick of [...ticks]) tick(now);
  if (ticks.size) requestAnimationFrame(frame);
  else running = false;
}

// Returns the function that takes the tick off again.
export function onAnimationFrame(tick) {
  ticks.add(tick);
  if (!running) {
    running = true;
    requestAnimationFrame(frame);
  }
  return () => ticks.delete(tick);
}
