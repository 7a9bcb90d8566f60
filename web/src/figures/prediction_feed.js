// Following the live prediction of one dataset for one mass case as rotaryd
// recomputes it after every point. A `prediction` event with its curves (the stream
// is opened with ?detail=prediction) is drawn as it comes; a compact one (replayed
// after a reconnection) shows its modes and makes the curves be fetched, one fetch
// in flight at a time. Which answer is newest is decided by order, not clocks: a
// fetch whose answer comes back after something else was drawn is dropped, and
// following another dataset or mass case starts afresh, so an answer for the one
// before never reaches the screen.
import { coalesced } from './live.js';

// Events waiting for a fetched redraw: {since (the first's arrival), pointsUsed
// (the most any announced)}.
const waitingFor = (w, since, pointsUsed) =>
  w ? { since: Math.min(w.since, since), pointsUsed: Math.max(w.pointsUsed, pointsUsed) } : { since, pointsUsed };

// load(datasetId, massCaseId) → the GET …/prediction answer; show(p, source, first)
// draws it (first: the first drawn for this target); showModes(modes, source) for
// the modes a compact event carries; onError(e, target) for a failed load;
// record(kind, since) times an event-driven redraw. retryMs: how soon to fetch
// again when the answer covers fewer points than an event announced.
export function createPredictionFeed({ load, show, showModes, onError = () => {}, record, retryMs = 20, setTimer = setTimeout }) {
  // {datasetId, massCaseId, shown, drawn (a count), waiting, pushed, held}
  let target = null;

  const sourceOf = (p, t) => `${p?.source === 'live' ? 'live' : 'stored'} prediction, mass case ${t.massCaseId}`;

  async function adopt(t, p, source) {
    t.drawn += 1;
    const first = t.shown === null;
    t.shown = p;
    await show(p, source, first);
  }

  const fetchNow = coalesced(async () => {
    const t = target;
    if (!t || t.held) return;
    const covered = t.waiting;
    t.waiting = null;
    const drawnBefore = t.drawn;
    let p = null;
    let source;
    try {
      p = await load(t.datasetId, t.massCaseId);
      source = sourceOf(p, t);
    } catch (e) {
      onError(e, t);
      source = e.status === 404 ? `dataset ${t.datasetId} has no prediction yet` : 'no prediction';
    }
    // Another target, an inline prediction shown meanwhile, or a pushed one drawn
    // while this was on its way (the next event brings a newer one anyway).
    if (t !== target || t.held || t.drawn !== drawnBefore) return;
    await adopt(t, p, source);
    if (covered && p && p.points_used < covered.pointsUsed) {
      t.waiting = waitingFor(t.waiting, covered.since, covered.pointsUsed);
      setTimer(fetchNow, retryMs);
    } else if (covered) {
      record('prediction', covered.since);
    }
  });

  // The latest pushed prediction of the current target, timed from the first that
  // arrived since the last drawing.
  const drawPushed = coalesced(async () => {
    const t = target;
    const pushed = t?.pushed;
    if (!pushed || t.held) return;
    t.pushed = null;
    await adopt(t, pushed.p, sourceOf(pushed.p, t));
    record('prediction', pushed.since);
  });

  return {
    // Follows a dataset's prediction for a mass case from now on (null: nothing).
    follow(datasetId, massCaseId) {
      target = massCaseId == null ? null : { datasetId, massCaseId, shown: null, drawn: 0, waiting: null, pushed: null, held: false };
      fetchNow();
    },
    // While an inline prediction is shown, events are not drawn; release fetches.
    hold() {
      if (target) target.held = true;
    },
    release() {
      if (!target) return;
      target.held = false;
      target.waiting = null;
      target.pushed = null;
      fetchNow();
    },
    // After a reconnection: what was announced meanwhile may have been missed.
    refresh: () => fetchNow(),
    // A `prediction` event; true if it is the followed one's.
    event(data, at) {
      const t = target;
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
    shown: () => target?.shown ?? null,
  };
}
