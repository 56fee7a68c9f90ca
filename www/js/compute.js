// Runs jobs in a module worker. A new job supersedes the running one: the worker is
// terminated and restarted, so the page never waits for a stale result.

let worker = null;
let pending = null;
let nextId = 1;

function start() {
  worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  worker.onmessage = (ev) => {
    const msg = ev.data;
    if (!pending || msg.id !== pending.id) return;
    const { resolve, reject } = pending;
    pending = null;
    if (msg.ok) resolve(msg.result); else reject(new Error(msg.error));
  };
  worker.onerror = (ev) => {
    if (pending) { pending.reject(new Error(ev.message || 'the worker failed')); pending = null; }
    worker.terminate();
    worker = null;
  };
}

/** Cancels the running job, if any; its promise rejects with `cancelled`. */
export function cancel() {
  if (!pending) return;
  pending.reject(Object.assign(new Error('cancelled'), { cancelled: true }));
  pending = null;
  worker.terminate();
  worker = null;
}

/** Runs `job` (`{kind, ...}`) in the worker; resolves with its result. */
export function run(job) {
  cancel();
  if (!worker) start();
  const id = nextId++;
  return new Promise((resolve, reject) => {
    pending = { id, resolve, reject };
    worker.postMessage({ id, job });
  });
}
