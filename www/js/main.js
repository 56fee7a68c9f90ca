// Page setup: load the wasm module, then wire each section.
import init, { limits } from '../pkg/gyroarray_web.js';
import { setup as setupSimulation } from './sim-section.js';
import { setup as setupTheory } from './theory-section.js';
import { setup as setupCorrelation } from './correlation-section.js';
import { setup as setupData } from './data-section.js';
import { setup as setupPassport } from './passport-section.js';
import { setup as setupReproduce } from './reproduce-section.js';
import { setup as setupPlan } from './plan-section.js';
import { setup as setupWhatIf } from './whatif-section.js';
import { setup as setupStale } from './stale.js';
import { setup as setupUrlState } from './url-state.js';
import { setup as setupExercises } from './exercises.js';
import { setup as setupOffline } from './offline.js';

const status = document.getElementById('load-status');
try {
  await init();
  // Section 1's √q_ω starts at the core's default, before any section reads the form.
  document.getElementById('f-qw').value = String(JSON.parse(limits()).sqrt_q_omega_deg_h_rt_s);
  for (const setup of [setupTheory, setupCorrelation, setupData, setupPassport, setupReproduce, setupPlan, setupWhatIf, setupStale, setupUrlState]) {
    setup();
    await new Promise((next) => setTimeout(next));
  }
  // Section 1 takes the URL's settings before its first run; the exercises answer for them.
  const simulated = setupSimulation();
  setupExercises();
  status.textContent = '';
  document.body.dataset.ready = 'true';
  await simulated;
} catch (e) {
  status.textContent = 'The page could not start: ' + (e instanceof Error ? e.message : String(e));
  status.classList.add('error');
}
// Once the first view is drawn (or the page failed to start): offline use, and the log readers fetched when idle.
setupOffline();
const prefetch = () => {
  for (const url of [new URL('../pkg/gyroarray_web_logs.js', import.meta.url), new URL('../pkg/gyroarray_web_logs_bg.wasm', import.meta.url)]) fetch(url).catch(() => {});
};
if ('requestIdleCallback' in self) requestIdleCallback(prefetch); else setTimeout(prefetch, 1000);
