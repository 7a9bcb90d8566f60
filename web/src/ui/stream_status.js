// The header's word on the event stream (events.js's onStatus): its state in
// data-state and the text, the reason in the tooltip.

const STREAM_TEXT = {
  connecting: 'live: connecting…',
  open: 'live',
  retrying: 'live: reconnecting',
  failed: 'live: refused',
  closed: 'live: off',
};

export function streamStatus(element) {
  return (state, detail) => {
    element.dataset.state = state;
    element.textContent = STREAM_TEXT[state];
    element.title = detail ?? '';
  };
}
