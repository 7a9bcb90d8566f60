// The Trainer tab: the student's cockpit. Before the flight, the start form
// (form.js) and the chosen item's brief (brief.js); during it, the instruments
// and readouts (cockpit.js) drawn from the newest state frame on each animation
// frame, the controls from the keyboard (keyboard.js) and a gamepad
// (gamepad_panel.js), sent to the session over its WebSocket (flight.js); after
// it, the card verdict, metrics and figures (results.js). The instructor's
// screen is its own tab (instructor.js).
import { createCockpit } from './cockpit.js';
import { bindKeyboard } from './keyboard.js';
import { createFlight } from './flight.js';
import { mountTrainerForm } from './form.js';
import { onAnimationFrame } from './frame_loop.js';
import { createGamepadPanel } from './gamepad_panel.js';
import { flightResults } from './results.js';
import './trainer.css';

export function mountTrainer(root, { api }) {
  const q = (testid) => root.querySelector(`[data-testid=${testid}]`);
  const slot = (name) => root.querySelector(`[data-slot=${name}]`);
  const cockpit = createCockpit('cockpit');
  slot('cockpit-instruments').append(cockpit.instruments);
  slot('cockpit-readouts').append(cockpit.readouts);
  const gamepad = createGamepadPanel();
  slot('gamepad').append(gamepad.root);
  cockpit.reset();

  const ui = {
    status: q('trainer-status'), phases: q('trainer-phases'), frameError: q('trainer-frame-error'),
    command: q('cockpit-command'), cockpitEl: q('cockpit'), endButton: q('trainer-end'), formSlot: slot('trainer-form'),
  };
  const flight = createFlight({ api, cockpit, ui, results: flightResults(root, { api }) });
  mountTrainerForm(ui.formSlot, { api, briefBox: q('trainer-brief'), onStart: flight.start });
  ui.endButton.addEventListener('click', () => flight.end());
  flight.idle();

  bindKeyboard({ cockpit: ui.cockpitEl, active: () => !root.hidden && flight.flying, controls: () => flight.controls });
  onAnimationFrame((now) => {
    // Another tab shown: no key acts there (those held are let go) and the pad
    // is not read; the state frames are conflated until the tab comes back.
    if (root.hidden) {
      flight.controls?.releaseAll(now);
      return;
    }
    flight.tick(now, gamepad.poll());
  });
}
