// The page's wiring: sign-in with an API token, the role the token has, the
// panels, and the one event stream they all listen to.
import { mountDatasetView } from './dataset/view.js';
import { openEvents } from './events.js';
import { mountRuns } from './runs/panel.js';
import { redrawTimings } from './redraw_timings.js';
import { mountSimulations } from './simulations/panel.js';
import { mountInstructor } from './trainer/instructor.js';
import { mountTrainer } from './trainer/panel.js';
import { mountSignIn, mountSignOut } from './ui/sign_in.js';
import { streamStatus } from './ui/stream_status.js';
import { mountTabs } from './ui/tabs.js';
// uPlot's own rules first, so that the page's can refine them.
import 'uplot/dist/uPlot.min.css';
import './style.css';

// The browser tests' build (vite build --mode timings) times every redraw an event
// causes in window.__rotary.redraws, made here before any panel is mounted, for the
// benchmark. The production build has no such hook: Vite replaces MODE with
// "production", and this branch and redraw_timings.js are left out of the bundle.
const recordRedraw = import.meta.env.MODE === 'timings' ? redrawTimings() : undefined;

const q = (testid) => document.querySelector(`[data-testid=${testid}]`);

function start(api, session) {
  // Predictions with their curves: the figures redraw from the event, without a
  // fetch per prediction (which took most of the time from event to figure).
  const onStatus = streamStatus(q('stream-status'));
  const events = openEvents(api, {}, { onStatus, path: '/api/v1/events?detail=prediction' });
  const context = { api, events, role: session.role };
  mountRuns(q('runs-panel'), context);
  mountDatasetView(q('dataset-root'), { ...context, recordRedraw });
  mountSimulations(q('simulation-panel'), context);
  mountTrainer(q('trainer-panel'), context);
  // The instructor's screen is for operators and admins: an engineer has no tab.
  const instructs = session.role === 'operator' || session.role === 'admin';
  if (instructs) mountInstructor(document.querySelector('[data-slot=instructor]'), context);
  mountTabs(['runs', 'dataset', 'simulations', 'trainer', ...(instructs ? ['instructor'] : [])]);
  mountSignOut(() => events.close());
}

mountSignIn(start);
