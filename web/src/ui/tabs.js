// The panels as tabs: one shown at a time, chosen by the location's hash (#runs,
// #dataset, #simulations, #trainer, #instructor) so that a reload or a link keeps
// the panel; a hidden panel's elements exist but are not visible. A tab the role
// has not (the instructor's, for an engineer) is not offered.

function showPanel(panels, name) {
  const panel = panels.includes(name) ? name : panels[0];
  for (const section of document.querySelectorAll('main > .panel')) section.hidden = section.dataset.panel !== panel;
  for (const button of document.querySelectorAll('nav.tabs button')) {
    if (button.dataset.panel === panel) button.setAttribute('aria-current', 'page');
    else button.removeAttribute('aria-current');
  }
}

// panels: the data-panel names, the first shown when the hash names none.
export function mountTabs(panels) {
  document.querySelector('nav.tabs').hidden = false;
  for (const button of document.querySelectorAll('nav.tabs button')) {
    if (!panels.includes(button.dataset.panel)) {
      button.remove();
      continue;
    }
    button.addEventListener('click', () => {
      location.hash = button.dataset.panel;
    });
  }
  addEventListener('hashchange', () => showPanel(panels, location.hash.slice(1)));
  showPanel(panels, location.hash.slice(1));
}
