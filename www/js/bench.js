// Bench page: runs the bench module's benchOp (tests/bench/web, built by `make bench-wasm`
// into bench-pkg/) for each operation and size, fills the table, and leaves the results in
// window.benchResults (body[data-done="true"] when finished).

const params = new URLSearchParams(location.search);
// 'scaled': only the operations run at the sizes; 'fixed': only the preset runs (their own size);
// 'whatif': the page's what-if step (whatIfSteps).
const part = params.get('part') ?? 'all';
const sizes = (params.get('sizes') ?? '1e5,1e6,1e7').split(',').map(Number);
const repeat = Number(params.get('repeat') ?? 5);
const status = document.getElementById('bench-status');
const tbody = document.querySelector('#bench-table tbody');

function fmtTime(s) {
  return s < 1e-3 ? `${(s * 1e6).toFixed(1)} µs` : `${(s * 1e3).toFixed(2)} ms`;
}

function addRow(r, label) {
  const throughput = r.throughput == null ? '—' : `${(r.throughput / 1e6).toFixed(1)} M ${r.unit}`;
  const cells = [r.op, r.samples.toLocaleString('en'), fmtTime(r.median_s),
    `${fmtTime(r.min_s)}–${fmtTime(r.max_s)}`, String(r.runs), throughput,
    `${(r.wasm_memory_bytes / 2 ** 20).toFixed(0)} MiB`];
  const tr = document.createElement('tr');
  tr.title = label ?? '';
  for (const c of cells) tr.append(Object.assign(document.createElement('td'), { textContent: c }));
  tbody.append(tr);
}

// Lets the page repaint between operations.
const breathe = () => new Promise((resolve) => setTimeout(resolve, 0));

async function main() {
  // Loaded here, not imported above: part=whatif needs only the page's module.
  const { default: init, benchOp, benchOps, benchRelease } = await import('../bench-pkg/gyroarray_bench_web.js');
  await init();
  const catalogue = new Map(JSON.parse(benchOps()).map((op) => [op.name, op]));
  const ops = params.get('ops') ? params.get('ops').split(',') : [...catalogue.keys()];
  // An unknown name counts as a scaled operation; benchOp refuses it with the list.
  const fixed = (op) => catalogue.get(op)?.fixed_size === true;
  const results = [];
  const jobs = [];
  if (part !== 'fixed') for (const n of sizes) for (const op of ops) if (!fixed(op)) jobs.push([op, n]);
  if (part !== 'scaled') for (const op of ops) if (fixed(op)) jobs.push([op, 0]);
  for (const [op, n] of jobs) {
    status.textContent = `Running ${op}${n ? ` at ${n.toLocaleString('en')} samples` : ''}…`;
    await breathe();
    try {
      const r = JSON.parse(benchOp(op, n || sizes[0], repeat));
      results.push(r);
      addRow(r, catalogue.get(op)?.label);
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

// part=whatif: the page's what-if step (www/js/whatif-section.js) as a slider moves it:
// the core's whatIf for the config, then the RF chart and Figure 11 drawn on canvases of
// the page's size, for STEPS values of each slider from each preset. Uses the page's own
// module (pkg/, `make wasm`), not bench-pkg/.
async function whatIfSteps() {
  const STEPS = Number(params.get('steps') ?? 40);
  const page = await import('../pkg/gyroarray_web.js');
  await page.default();
  const canvas = (w, h) => Object.assign(document.createElement('canvas'), { width: w, height: h });
  const rf = canvas(640, 400);
  const fig11 = canvas(960, 420);
  document.body.append(rf, fig11);
  const sliders = {
    // The slider's own range (www/js/whatif-section.js: 1 to 16; larger N is typed in
    // section 1's box, not stepped).
    gyros: (k) => 1 + (k % 16),
    rrw_correlation: (k) => -0.1 + 0.9 * (k / STEPS),
    arw_deg_rt_h: (k) => 0.01 * 1000 ** (k / STEPS),
    rrw_deg_h_rt_h: (k) => 1e4 ** (k / STEPS),
    'filter.sqrt_q_omega_deg_h_rt_s': (k) => 10 * 1e5 ** (k / STEPS),
  };
  const results = [];
  for (const { name } of JSON.parse(page.presets())) {
    const base = JSON.parse(page.presetConfig(name));
    // The page draws the what-if when a preset is chosen, before any slider moves: that
    // first drawing (the module's code compiled on first use) is not a step.
    const first = JSON.parse(page.whatIf(JSON.stringify(base)));
    if (first.rf_chart) page.drawChart(rf, JSON.stringify(first.rf_chart.chart));
    page.drawChart(fig11, JSON.stringify(first.charts.fig11));
    for (const [key, value] of Object.entries(sliders)) {
      status.textContent = `What-if steps: ${name}, ${key}…`;
      await breathe();
      const times = [];
      for (let k = 0; k < STEPS; k++) {
        const cfg = structuredClone(base);
        const path = key.split('.');
        let o = cfg;
        for (const p of path.slice(0, -1)) o = (o[p] ??= {});
        o[path.at(-1)] = value(k);
        const json = JSON.stringify(cfg);
        if (page.checkConfig(json)) continue; // ρ below −1/(N−1): the slider stops before it
        const t0 = performance.now();
        const v = JSON.parse(page.whatIf(json));
        if (v.rf_chart) page.drawChart(rf, JSON.stringify(v.rf_chart.chart));
        page.drawChart(fig11, JSON.stringify(v.charts.fig11));
        times.push(performance.now() - t0);
      }
      times.sort((a, b) => a - b);
      const r = { op: `whatif-step ${name} ${key}`, samples: 0, median_s: times[times.length >> 1] / 1e3, min_s: times[0] / 1e3,
        max_s: times.at(-1) / 1e3, runs: times.length, throughput: null, wasm_memory_bytes: 0 };
      results.push(r);
      addRow(r);
    }
  }
  window.benchResults = results;
  status.textContent = `Done: ${results.length} measurements; slowest step ${(Math.max(...results.map((r) => r.max_s)) * 1e3).toFixed(1)} ms.`;
  document.body.dataset.done = 'true';
}

(part === 'whatif' ? whatIfSteps() : main()).catch((e) => {
  status.textContent = 'The benchmark failed: ' + (e instanceof Error ? e.message : String(e));
  status.classList.add('error');
  window.benchResults = [{ error: status.textContent }];
  document.body.dataset.done = 'true';
});
