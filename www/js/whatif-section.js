// The start panel and the what-if panel: sliders (each with a number box) that move
// section 1's fields; each step redraws the theory's RF curve, Figure 11 and the headline
// numbers from the core's closed forms on the main thread (no simulation, no worker), once
// per animation frame however fast the slider moves.
import { formatDuration, limits, whatIf } from '../pkg/gyroarray_web.js';
import { draw } from './render.js';
import { readConfig } from './state.js';
import { onRun } from './sim-section.js';

const form = document.getElementById('sim-form');

// The sliders: the field they move, their range, and whether the track is logarithmic.
// N's track stops at 16, where a step still takes well under 50 ms (tests/bench/whatif.mjs);
// its box takes up to section 1's 64, at a few hundred ms a step beyond 30 gyros.
const SLIDERS = [
  { key: 'gyros', label: 'gyros N', min: 1, max: 16, step: 1 },
  { key: 'rrw_correlation', label: 'RRW correlation ρ', min: -0.99, max: 0.99, step: 0.001 },
  { key: 'arw_deg_rt_h', label: 'ARW (°/√h)', min: 0.01, max: 10, log: true },
  { key: 'rrw_deg_h_rt_h', label: 'RRW (°/h^1.5)', min: 1, max: 10000, log: true },
  { key: 'filter.sqrt_q_omega_deg_h_rt_s', label: '√q_ω (°/h/√s)', min: 10, max: 1e6, log: true },
];
const LOG_STEPS = 1000;

const field = (key) => form.querySelector(`[data-key="${CSS.escape(key)}"]`);

function toTrack(s, v) {
  if (!s.log) return v;
  return (Math.log10(v) - Math.log10(s.min)) / (Math.log10(s.max) - Math.log10(s.min)) * LOG_STEPS;
}

function fromTrack(s, t) {
  if (!s.log) return Number(t);
  const v = 10 ** (Math.log10(s.min) + (Number(t) / LOG_STEPS) * (Math.log10(s.max) - Math.log10(s.min)));
  return Number(v.toPrecision(3));
}

/** ρ's slider stops a step inside the core's positive-definite range of section 1's N. */
function rhoBounds() {
  const lower = JSON.parse(limits(Number(field('gyros').value))).rho_lower ?? -0.99;
  return { min: Math.ceil((lower + 1e-3) * 1000) / 1000, max: 0.99 };
}

const rows = new Map(); // key -> { range, box, s }

function buildSliders() {
  const holder = document.getElementById('whatif-sliders');
  for (const s of SLIDERS) {
    const id = 'wi-' + s.key.replace(/\W/g, '-');
    const row = document.createElement('div');
    row.className = 'slider';
    const label = Object.assign(document.createElement('label'), { htmlFor: id, textContent: s.label });
    const range = Object.assign(document.createElement('input'), { type: 'range', id });
    range.dataset.slider = s.key;
    if (s.log) Object.assign(range, { min: 0, max: LOG_STEPS, step: 1 });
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
  const { min, max } = rhoBounds();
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
  const caption = document.getElementById('whatif-rf-caption');
  const rho = v.numbers.rho;
  caption.textContent = rho === null
    ? 'Drift reduction factor against N (eq. 27) for uncorrelated gyros: section 1 gives ρ as a matrix, which no single curve shows.'
    : `Drift reduction factor against N (eq. 27) for section 1's ρ = ${rho}${rho === 0 ? '' : ' and for uncorrelated gyros (ρ = 0)'}; the array has ${v.numbers.gyros === 1 ? '1 gyro' : v.numbers.gyros + ' gyros'}.`;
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
