// Following the live prediction of one dataset for one mass case as rotaryd
// recomputes it after every point. A `prediction` event with its curves (the stream
// is opened with ?detail=prediction) is drawn as it comes; a compact one (replayed
// after a reconnection) shows its modes and makes the curves be fetched, one fetch
// in flight at a time. Which answer is newest is decided by order, not clocks: a
// fetch whose answer comes back after something else was drawn is dropped, and
// following another dataset or mass case starts afresh, so an answer for the one
// before never reaches the screen.
import { coalesced } from '../coalesced.js';

// Events waiting for a fetched redraw: {since (the first's arrival), pointsUsed
// (the most any announced)}.
const waitingFor = (w, since, pointsUsed) =>
  w ? { since: Math.min(w.since, since), pointsUsed: Math.max(w.pointsUsed, pointsUsed) } : { since, pointsUsed };

const sourceOf = (p, t) => `${p?.source === 'live' ? 'live' : 'stored'} prediction, mass case ${t.massCaseId}`;

async function adopt(deps, t, p, source) {
  t.drawn += 1;
  const first = t.shown === null;
  t.shown = p;
  await deps.show(p, source, first);
}

// One fetch of the current target's prediction, then its drawing, unless something
// newer was drawn (or the target changed) while it was on its way.
async function fetchOnce(state, deps, again) {
  const t = state.target;
  if (!t || t.held) return;
  const covered = t.waiting;
  t.waiting = null;
  const drawnBefore = t.drawn;
  let p = null;
  let source;
  try {
    p = await deps.load(t.datasetId, t.massCaseId);
    source = sourceOf(p, t);
  } catch (e) {
    deps.onError(e, t);
    source = e.status === 404 ? `dataset ${t.datasetId} has no prediction yet` : 'no prediction';
  }
  // Another target, an inline prediction shown meanwhile, or a pushed one drawn
  // while this was on its way (the next event brings a newer one anyway).
  if (t !== state.target || t.held || t.drawn !== drawnBefore) return;
  await adopt(deps, t, p, source);
  if (covered && p && p.points_used < covered.pointsUsed) {
    t.waiting = waitingFor(t.waiting, covered.since, covered.pointsUsed);
    deps.setTimer(again, deps.retryMs);
  } else if (covered) {
    deps.record('prediction', covered.since);
  }
}

// The latest pushed prediction of the current target, timed from the first that
// arrived since the last drawing.
async function drawLatestPushed(state, deps) {
  const t = state.target;
  const pushed = t?.pushed;
  if (!pushed || t.held) return;
  t.pushed = null;
  await adopt(deps, t, pushed.p, sourceOf(pushed.p, t));
  deps.record('prediction', pushed.since);
}

// load(datasetId, massCaseId) → the GET …/prediction answer; show(p, source, first)
// draws it (first: the first drawn for this target); showModes(modes, source) for
// the modes a compact event carries; onError(e, target) for a failed load;
// record(kind, since) times an event-driven redraw. retryMs: how soon to fetch
// again when the answer covers fewer points than an event announced.
export function createPredictionFeed({ load, show, showModes, onError = () => {}, record, retryMs = 20, setTimer = setTimeout }) {
  const deps = { load, show, onError, record, retryMs, setTimer };
  // target: {datasetId, massCaseId, shown, drawn (a count), waiting, pushed, held}
  const state = { target: null };
  const fetchNow = coalesced(() => fetchOnce(state, deps, fetchNow));
  const drawPushed = coalesced(() => drawLatestPushed(state, deps));

  return {
    // Follows a dataset's prediction for a mass case from now on (null: nothing).
    follow(datasetId, massCaseId) {
      state.target =
        massCaseId == null ? null : { datasetId, massCaseId, shown: null, drawn: 0, waiting: null, pushed: null, held: false };
      fetchNow();
    },
    // While an inline prediction is shown, events are not drawn; release fetches.
    hold() {
      if (state.target) state.target.held = true;
    },
    release() {
      const t = state.target;
      if (!t) return;
      Object.assign(t, { held: false, waiting: null, pushed: null });
      fetchNow();
    },
    // After a reconnection: what was announced meanwhile may have been missed.
    refresh: () => fetchNow(),
    // A `prediction` event; true if it is the followed one's.
    event(data, at) {
      const t = state.target;
      if (!t || t.held || data.dataset_id !== t.datasetId || data.mass_case_id !== t.massCaseId) return false;
      if (data.curves) {
        t.pushed = { p: data, since: t.pushed?.since ?? at };
        drawPushed();
      } else {
        t.waiting = waitingFor(t.waiting, at, data.points_used);
        showModes(data.modes, sourceOf(data, t));
        fetchNow();
      }
      return true;
    },
    // The prediction drawn for the current target (null before one).
    shown: () => state.target?.shown ?? null,
  };
}
