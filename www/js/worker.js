// Module worker: computes with the first view's module, and from a log's first read with the log
// readers' (gyroarray_web_logs). It never draws (plotters-canvas needs the main thread's canvas).
import init, { analyse, exerciseSpreadAnswer, gainViews, monteCarlo, rateUnits, reproduce, simulateCsv } from '../pkg/gyroarray_web.js';
// The test build's exports, read from the namespace: a named import of an export the
// page's build lacks would stop this module from loading.
import * as testExports from '../pkg/gyroarray_web.js';

const ready = init();
let logsModule = null;
const logs = () => (logsModule ??= import('../pkg/gyroarray_web_logs.js')
  .then(async (m) => ({ ...m, memory: (await m.default()).memory })));

async function sha256Hex(text) {
  const digest = await crypto.subtle.digest('SHA-256', new TextEncoder().encode(text));
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

const jobs = {
  analyse: ({ config }) => JSON.parse(analyse(config)),
  gain: ({ config }) => JSON.parse(gainViews(config)),
  data: async ({ bytes, options }) => JSON.parse((await logs()).analyseData(bytes, JSON.stringify(options))),
  // A File, read a piece at a time (FileReaderSync: workers only), with the reading's
  // progress posted as it goes.
  file: async ({ file, options }, progress) => {
    const { analyseFile, memory } = await logs();
    const reader = new FileReaderSync();
    const read = (offset, length) => new Uint8Array(reader.readAsArrayBuffer(file.slice(offset, offset + length)));
    const r = JSON.parse(analyseFile(read, file.size, JSON.stringify(options), progress));
    r.wasm_memory_bytes = memory.buffer.byteLength;
    return r;
  },
  units: () => JSON.parse(rateUnits()),
  montecarlo: ({ config, runs }) => JSON.parse(monteCarlo(config, runs)),
  reproduce: ({ name }) => JSON.parse(reproduce(name)),
  // Section 8's exercises that need a simulation or a log.
  exerciseSpread: ({ config, runs }) => JSON.parse(exerciseSpreadAnswer(config, runs)),
  exerciseLog: async ({ bytes, file, sqrtQ }) => JSON.parse((await logs()).exerciseLogAnswer(bytes, file, sqrtQ)),
  async csv({ config }) {
    const text = simulateCsv(config);
    return { text, sha256: await sha256Hex(text) };
  },
};
if (typeof testExports.panicForTests === 'function') jobs.panic = () => testExports.panicForTests();

self.onmessage = async (ev) => {
  const { id, job } = ev.data;
  try {
    await ready;
    const handler = jobs[job.kind];
    if (!handler) throw new Error(`unknown job '${job.kind}'`);
    const progress = (stage, fraction, words) => self.postMessage({ id, progress: { stage, fraction, words } });
    self.postMessage({ id, ok: true, result: await handler(job, progress) });
  } catch (e) {
    // A RuntimeError is a trap (a panic inside the module): this instance may be broken,
    // so the page replaces the worker before the next job.
    const fatal = e instanceof WebAssembly.RuntimeError;
    const message = e instanceof Error ? e.message : String(e);
    // The input a refusal names (the module's `kind`), or null.
    const kind = (!fatal && e?.kind) || null;
    self.postMessage({ id, ok: false, fatal, kind, error: fatal ? `internal error in the module (${message}); please report it` : message });
  }
};
