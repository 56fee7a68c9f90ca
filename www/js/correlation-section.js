// Section 6: the Monte Carlo of both correlation estimators over many seeds.
import { formatDuration, limits as coreLimits } from '../pkg/gyroarray_web.js';
import { currentConfig } from './sim-section.js';
import { run } from './compute.js';
import { table } from './render.js';
import { computed } from './stale.js';

export function setup() {
  const limits = JSON.parse(coreLimits()).runs;
  const form = document.getElementById('mc-form');
  const status = document.getElementById('mc-status');
  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    const err = form.querySelector('[data-err="runs"]');
    err.textContent = '';
    const text = form.querySelector('#mc-runs').value.trim();
    const runs = Number(text);
    if (!/^\d+$/.test(text) || runs < limits.min || runs > limits.max) {
      err.textContent = `runs: a whole number from ${limits.min} to ${limits.max}`;
      return;
    }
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
