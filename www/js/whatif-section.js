// The start panel and the what-if panel: sliders (each with a number box) that move
// section 1's fields; each step redraws the theory's RF curve, Figure 11 and the headline
// numbers from the core's closed forms on the main thread (no simulation, no worker), once
// per animation frame however fast the slider moves.
import { formatDuration, whatIf, whatIfSliders } from '../pkg/gyroarray_web.js';
import { draw } from './render.js';
import { readConfig } from './state.js';
import { onRun } from './sim-section.js';

const form = document.getElementById('sim-form');

// The sliders (the field each moves, its label and track) are the module's: whatIfSliders(N).
const sliders = (n) => JSON.parse(whatIfSliders(Number(n)));
const LOG_STEPS = 1000;

const field = (key) => form.querySelector(`[data-key="${CSS.escape(key)}"]`);

function toTrack(s, v) {
  if (s.step !== null) return v;
  return (Math.log10(v) - Math.log10(s.min)) / (Math.log10(s.max) - Math.log10(s.min)) * LOG_STEPS;
}

function fromTrack(s, t) {
  if (s.step !== null) return Number(t);
  const v = 10 ** (Math.log10(s.min) + (Number(t) / LOG_STEPS) * (Math.log10(s.max) - Math.log10(s.min)));
  return Number(v.toPrecision(3));
}

const rows = new Map(); // key -> { range, box, s }

function buildSliders() {
  const holder = document.getElementById('whatif-sliders');
  for (const s of sliders(field('gyros').value)) {
    const id = 'wi-' + s.key.replace(/\W/g, '-');
    const row = document.createElement('div');
    row.className = 'slider';
    const label = Object.assign(document.createElement('label'), { htmlFor: id, textContent: s.label });
    const range = Object.assign(document.createElement('input'), { type: 'range', id });
    range.dataset.slider = s.key;
    if (s.step === null) Object.assign(range, { min: 0, max: LOG_STEPS, step: 1 });
    else Object.assign(range, { min: s.min, max: s.max, step: s.step });
    const box = Object.assign(document.createElement('input'), { type: 'number', id: id + '-box', step: 'any' });
    box.dataset.sliderBox = s.key;
    box.setAttribute('aria-label', s.label + ', typed');
    range.addEventListener('input', () => setField(s, fromTrack(s, range.value)));
    box.addEventListener('input', () => { if (box.value.trim() !== '' && Number.isFinite(Number(box.value))) setField(s, Number(box.value), box); });
    row.append(label, range, box);
    holder.append(row);
    rows.set(s.key, { range, box, s });
  }
}

/** Writes `value` into section 1's field and tells its listeners (live figures, section 4,
 * the out-of-date marks), as typing there would. */
function setField(s, value, from = null) {
  const el = field(s.key);
  el.value = String(value);
  el.dispatchEvent(new Event('input', { bubbles: true }));
  syncFromForm(from);
}

/** Puts section 1's values on the sliders; a field holding a list or a matrix leaves its
 * slider where it is, disabled, and says so in its box. */
function syncFromForm(except = null) {
  const { min, max } = sliders(field('gyros').value).find((s) => s.key === 'rrw_correlation');
  const rho = rows.get('rrw_correlation');
  rho.range.min = String(min);
  rho.range.max = String(max);
  for (const { range, box, s } of rows.values()) {
    const text = field(s.key).value.trim();
    const v = Number(text);
    const single = text !== '' && Number.isFinite(v);
    range.disabled = !single;
    if (single) {
      range.value = String(toTrack(s, v));
      if (box !== except) box.value = text;
    } else if (box !== except) {
      box.value = '';
      box.placeholder = text === '' ? 'default' : 'per gyro';
    }
  }
}

let pending = false;
let lastStepMs = null;

/** Redraws the panel for section 1's current fields, once per frame. */
export function schedule() {
  if (pending) return;
  pending = true;
  requestAnimationFrame(() => { pending = false; step(); });
}

function step() {
  const numbers = document.getElementById('whatif-numbers');
  const t0 = performance.now();
  let v;
  try {
    v = JSON.parse(whatIf(JSON.stringify(readConfig(form))));
  } catch (e) {
    numbers.textContent = 'Not drawn: ' + (e instanceof Error ? e.message : String(e));
    numbers.classList.add('error');
    return;
  }
  numbers.classList.remove('error');
  if (v.rf_chart) draw('whatif-rf', v.rf_chart.chart);
  document.getElementById('whatif-rf-caption').textContent = v.rf_caption;
  draw('whatif-fig11', v.charts.fig11);
  numbers.textContent = v.numbers.text;
  lastStepMs = performance.now() - t0;
  numbers.dataset.stepMs = lastStepMs.toFixed(1);
  numbers.dataset.rf = String(v.numbers.rf);
  numbers.dataset.bandwidthHz = v.numbers.bandwidth_hz === null ? '' : String(v.numbers.bandwidth_hz);
}

/** The start panel's Table 1 button, and its run-time estimate: four runs like the default
 * one, which is Table 1's setup for ρ = −0.13. */
function setupStart() {
  const button = document.getElementById('start-paper');
  const time = document.getElementById('start-paper-time');
  button.addEventListener('click', () => {
    document.querySelector('[data-preset="table1"]').click();
    document.querySelector('table[data-result="table1"]').closest('section').scrollIntoView({ block: 'start' });
  });
  let estimated = false;
  onRun((json, analysis, ms) => {
    if (estimated || typeof ms !== 'number') return;
    estimated = true;
    time.textContent = `About ${formatDuration(4 * ms)} here: four runs like the ${formatDuration(ms)} one below.`;
  });
}

export function setup() {
  buildSliders();
  setupStart();
  syncFromForm();
  form.addEventListener('input', () => { syncFromForm(document.activeElement); schedule(); });
  onRun(() => { syncFromForm(); schedule(); });
  step();
}
