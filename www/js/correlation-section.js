// Section 6: the Monte Carlo of both correlation estimators over many seeds.
import { formatDuration } from '../pkg/gyroarray_web.js';
import { currentConfig } from './sim-section.js';
import { run } from './compute.js';
import { table } from './render.js';
import { computed } from './stale.js';
import { typed } from './state.js';

export function setup() {
  const form = document.getElementById('mc-form');
  const status = document.getElementById('mc-status');
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    const runs = typed(form, 'runs', form.querySelector('#mc-runs'));
    if (runs === undefined) return;
    const config = currentConfig();
    if (!config) {
      status.textContent = 'Run a simulation first: the Monte Carlo repeats it with other seeds.';
      return;
    }
    status.textContent = `Running ${runs} simulations…`;
    const t0 = performance.now();
    try {
      table('monte-carlo', await run({ kind: 'montecarlo', config, runs }));
      computed(['monte-carlo'], config);
      status.textContent = `Done in ${formatDuration(performance.now() - t0)}.`;
    } catch (e) {
      status.textContent = e.cancelled ? 'Cancelled.' : 'Monte Carlo failed: ' + e.message;
    }
  });
}
