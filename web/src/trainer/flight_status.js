// What the Trainer tab says of the flight: its state (trainer-status, data-state
// idle|starting|flying|ending|ended), the phases the server reported in order
// (trainer-phases, data-phases), and the last frame the server refused
// (trainer-frame-error, data-field and data-count: shown, never fatal).

const STATUS = {
  idle: () => 'Choose a trainer and a card item, then start the flight.',
  starting: (s) => `Session ${s.id}: connecting…`,
  flying: (s) => `Session ${s.id} flying — the keys act while the cockpit has the focus (click it).`,
  ending: (s) => `Session ${s.id}: ending…`,
  ended: (s, why) => `Session ${s.id} ended: ${why}.`,
};

// ui: {status, phases, frameError, endButton, formSlot}.
export function flightStatus(ui) {
  let phases = [];
  return {
    // The form is away while a flight is on; End is there while it can be.
    set(state, session = {}, why = '') {
      ui.status.dataset.state = state;
      ui.status.textContent = STATUS[state](session, why);
      ui.endButton.disabled = state !== 'flying' && state !== 'starting';
      ui.formSlot.hidden = state === 'starting' || state === 'flying' || state === 'ending';
    },
    notePhase(phase) {
      if (phase === undefined || phases[phases.length - 1] === phase) return;
      phases.push(phase);
      ui.phases.dataset.phases = JSON.stringify(phases);
      ui.phases.textContent = `Phases: ${phases.join(' → ')}`;
    },
    refused(m) {
      ui.frameError.dataset.field = m.field ?? '';
      ui.frameError.dataset.count = String(Number(ui.frameError.dataset.count ?? 0) + 1);
      ui.frameError.textContent = `The server refused a frame${m.field ? ` (${m.field})` : ''}: ${m.detail}`;
    },
    failed(text) {
      ui.frameError.textContent = text;
    },
    // A new flight: no phases, no refusals.
    reset() {
      phases = [];
      ui.phases.textContent = '';
      ui.phases.dataset.phases = '[]';
      ui.frameError.textContent = '';
      ui.frameError.dataset.field = '';
      ui.frameError.dataset.count = '0';
    },
  };
}
