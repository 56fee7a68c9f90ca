// Runs jobs in module workers, one per lane ('main' for analyses, 'live' for the quick
// filter updates), so a live update never cancels an analysis. Within a lane a new job
// supersedes the running one: its worker is terminated and restarted, and the old job's
// promise rejects with `cancelled`.

const lanes = new Map();
const listeners = new Set();
let nextId = 1;

function lane(name) {
  if (!lanes.has(name)) lanes.set(name, { worker: null, pending: null });
  return lanes.get(name);
}

function notify() {
  const busy = [...lanes.entries()].filter(([, l]) => l.pending).map(([n]) => n);
  for (const f of listeners) f(busy);
}

/** Calls `f(busyLaneNames)` whenever a job starts or ends. */
export function onBusy(f) {
  listeners.add(f);
}

function start(l) {
  l.worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  l.worker.onmessage = (ev) => {
    const msg = ev.data;
    if (!l.pending || msg.id !== l.pending.id) return;
    if (msg.progress) {
      l.pending.onProgress?.(msg.progress);
      return;
    }
    const { resolve, reject } = l.pending;
    l.pending = null;
    if (msg.fatal) {
      l.worker.terminate();
      l.worker = null;
    }
    notify();
    if (msg.ok) resolve(msg.result); else reject(Object.assign(new Error(msg.error), { kind: msg.kind }));
  };
  l.worker.onerror = (ev) => {
    ev.preventDefault();
    const p = l.pending;
    l.pending = null;
    l.worker.terminate();
    l.worker = null;
    notify();
    if (p) p.reject(new Error(ev.message || 'the computation stopped unexpectedly'));
  };
}

/** Cancels the running job of `name`, if any. */
export function cancel(name = 'main') {
  const l = lane(name);
  if (!l.pending) return;
  l.pending.reject(Object.assign(new Error('cancelled'), { cancelled: true }));
  l.pending = null;
  l.worker.terminate();
  l.worker = null;
  notify();
}

/**
 * Runs `job` (`{kind, ...}`) in lane `name`, transferring `transfer`; resolves with its
 * result, or rejects with an Error whose `kind` is the input the module's refusal names (null
 * if none). `onProgress({stage, fraction, words})` hears the job's progress, if it reports any.
 */
export function run(job, name = 'main', transfer = [], onProgress = null) {
  cancel(name);
  const l = lane(name);
  if (!l.worker) start(l);
  const id = nextId++;
  const promise = new Promise((resolve, reject) => { l.pending = { id, resolve, reject, onProgress }; });
  notify();
  l.worker.postMessage({ id, job }, transfer);
  return promise;
}
