// Bench page: runs the wasm module's benchOp for each operation and size, fills the table,
// and leaves the results in window.benchResults (body[data-done="true"] when finished).
import init, { benchOp, benchOps, benchRelease } from '../pkg/gyroarray_web.js';

const PRESET_OPS = new Set(['table1-4rho', 'experiment']);
const params = new URLSearchParams(location.search);
const sizes = (params.get('sizes') ?? '1e5,1e6,1e7').split(',').map(Number);
const repeat = Number(params.get('repeat') ?? 5);
const status = document.getElementById('bench-status');
const tbody = document.querySelector('#bench-table tbody');

function fmtTime(s) {
  return s < 1e-3 ? `${(s * 1e6).toFixed(1)} µs` : `${(s * 1e3).toFixed(2)} ms`;
}

/** Throughput as `gyroarray bench` counts it: gyro-samples/s for the array operations. */
function throughput(r) {
  if (r.gyros === 0) return '—';
  const array = r.gyros >= 4;
  const count = (r.op === 'table1-4rho' ? 4 : 1) * (array ? r.gyros : 1) * r.samples;
  return `${(count / r.median_s / 1e6).toFixed(1)} M ${array ? 'gyro-samples' : 'samples'}/s`;
}

function addRow(r) {
  const cells = [r.op, r.samples.toLocaleString('en'), fmtTime(r.median_s),
    `${fmtTime(r.min_s)}–${fmtTime(r.max_s)}`, String(r.runs), throughput(r),
    `${(r.wasm_memory_bytes / 2 ** 20).toFixed(0)} MiB`];
  const tr = document.createElement('tr');
  for (const c of cells) tr.append(Object.assign(document.createElement('td'), { textContent: c }));
  tbody.append(tr);
}

// Lets the page repaint between operations.
const breathe = () => new Promise((resolve) => setTimeout(resolve, 0));

async function main() {
  await init();
  const all = benchOps().split(',');
  const ops = params.get('ops') ? params.get('ops').split(',') : all;
  const results = [];
  const jobs = [];
  for (const n of sizes) for (const op of ops) if (!PRESET_OPS.has(op)) jobs.push([op, n]);
  for (const op of ops) if (PRESET_OPS.has(op)) jobs.push([op, 0]);
  for (const [op, n] of jobs) {
    status.textContent = `Running ${op}${n ? ` at ${n.toLocaleString('en')} samples` : ''}…`;
    await breathe();
    try {
      const r = JSON.parse(benchOp(op, n || sizes[0], repeat));
      results.push(r);
      addRow(r);
    } catch (e) {
      results.push({ op, samples: n, error: e instanceof Error ? e.message : String(e) });
      break; // a trap leaves the module unusable
    }
  }
  benchRelease();
  window.benchResults = results;
  status.textContent = `Done: ${results.length} measurements.`;
  document.body.dataset.done = 'true';
}

main().catch((e) => {
  status.textContent = 'The benchmark failed: ' + (e instanceof Error ? e.message : String(e));
  status.classList.add('error');
  window.benchResults = [{ error: status.textContent }];
  document.body.dataset.done = 'true';
});
