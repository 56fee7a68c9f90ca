// Section 1 (the model form) drives every analysis section: a run simulates, fuses and
// analyses in the worker, then each figure and table is drawn here.
import { checkConfig, formatDuration, formatNumber, matchingPreset, presetConfig, presets } from '../pkg/gyroarray_web.js';
import { clearErrors, formToParams, paramsToForm, readConfig, showError, showInputFields, strayParamsConfig, writeForm } from './state.js';
import { cancel, onBusy, run } from './compute.js';
import { download, draw, table } from './render.js';
import { showPassport } from './passport-section.js';
import { computed, computedAll } from './stale.js';
import { withPageParams } from './url-state.js';
import { showModels, showResolution } from './model-section.js';

const form = document.getElementById('sim-form');
const status = document.getElementById('sim-status');
let lastConfig = null;
const runListeners = new Set();

function say(text, isError = false) {
  status.textContent = text;
  status.classList.toggle('error', isError);
}

/** The config JSON of the form when it is valid; otherwise shows the message by its field. */
export function validatedConfig() {
  clearErrors(form);
  const json = JSON.stringify(readConfig(form));
  const problem = checkConfig(json);
  if (problem) {
    const { field, message } = JSON.parse(problem);
    showError(form, field, message);
    say('Not run: ' + message, true);
    return null;
  }
  return json;
}

/** The config of the last successful run. */
export function currentConfig() {
  return lastConfig;
}

/** Calls `f(config, analysis, milliseconds)` after each successful run. */
export function onRun(f) {
  runListeners.add(f);
}

/** Draws a run's view (of a simulation or of the user's file) in every section: figures and
 * tables of a run (`[data-run]`) that the view does not have are cleared, so nothing stale is
 * shown. */
export function showAnalysis(v, source) {
  const tables = { 'noise-terms': v.noise_terms, gain: v.gain, correlation: v.correlation };
  for (const canvas of document.querySelectorAll('canvas[data-run]')) {
    if (v.charts[canvas.id]) continue;
    canvas.getContext('2d').clearRect(0, 0, canvas.width, canvas.height);
    delete canvas.dataset.drawn;
    // A chart this run has none of (no truth for a log, no estimate) is not shown as an
    // empty box with export buttons.
    const fig = canvas.closest('figure');
    if (fig) fig.hidden = true;
  }
  for (const el of document.querySelectorAll('table[data-run]')) {
    if (!tables[el.dataset.result]) table(el.dataset.result, null);
  }
  for (const [id, spec] of Object.entries(v.charts)) draw(id, spec);
  for (const [name, t] of Object.entries(tables)) if (t) table(name, t);
  const notes = document.getElementById('analysis-notes');
  notes.replaceChildren(...v.analysis.notes.map((n) => Object.assign(document.createElement('li'), { textContent: n })));
  document.getElementById('source').textContent = `Results below are for ${source}.`;
  const inputNote = document.getElementById('input-note');
  inputNote.textContent = v.input_note ?? '';
  inputNote.hidden = !v.input_note;
  computedAll(null);
  showPassport(v.passport);
  showModels(v);
  showResolution(null);
}

/** Runs the form's config; resolves once everything is drawn. */
export async function runForm() {
  const json = validatedConfig();
  if (!json) return;
  say('Simulating and analysing…');
  const t0 = performance.now();
  try {
    const a = await run({ kind: 'analyse', config: json });
    showAnalysis(a, 'the simulated array (section 1)');
    lastConfig = json;
    computedAll(json);
    document.getElementById('export-csv').disabled = false;
    document.getElementById('csv-sha256').textContent = '—';
    history.replaceState(null, '', '?' + withPageParams(formToParams(form)).toString() + location.hash);
    const s = a.analysis.record;
    const ms = performance.now() - t0;
    say(`Simulated ${s.gyros} ${s.gyros === 1 ? 'gyro' : 'gyros'} × ${formatNumber(s.samples, 4)} samples at ${s.sample_rate_hz} Hz and analysed them in ${formatDuration(ms)}.`);
    for (const f of runListeners) f(json, a, ms);
  } catch (e) {
    if (!e.cancelled) say('Run failed: ' + e.message, true);
    else say('Cancelled.');
  }
}

/** Fills the form with a preset and runs it. */
export async function runPreset(name) {
  writeForm(form, JSON.parse(presetConfig(name)));
  clearErrors(form);
  showMatchingPreset();
  form.dispatchEvent(new Event('input', { bubbles: true }));
  await runForm();
}

// Figures 2 and 11 follow q_ω and ρ as they are typed, without a new simulation.
let liveTimer = null;
function liveUpdate() {
  clearTimeout(liveTimer);
  liveTimer = setTimeout(async () => {
    const json = JSON.stringify(readConfig(form));
    if (checkConfig(json)) return;
    try {
      const v = await run({ kind: 'gain', config: json }, 'live');
      for (const [id, spec] of Object.entries(v.charts)) draw(id, spec);
      table('gain', v.gain);
      computed([...Object.keys(v.charts), 'gain'], json);
    } catch (e) {
      if (!e.cancelled) say('Filter update failed: ' + e.message, true);
    }
  }, 150);
}

/** Shows in the preset menu the preset the form equals (after the core's defaults), or
 * "custom". */
function showMatchingPreset() {
  document.getElementById('preset').value = matchingPreset(JSON.stringify(readConfig(form)));
}

export function setup() {
  const presetSelect = document.getElementById('preset');
  for (const { name, label } of JSON.parse(presets())) presetSelect.append(new Option(label, name));
  presetSelect.addEventListener('change', () => { if (presetSelect.value) runPreset(presetSelect.value); });
  // The menu sits in the form: its own choice is not a field's edit.
  form.addEventListener('input', (ev) => { if (ev.target !== presetSelect) showMatchingPreset(); });
  form.querySelector('[data-key="input.kind"]').addEventListener('change', () => showInputFields(form));
  for (const key of ['filter.sqrt_q_omega_deg_h_rt_s', 'rrw_correlation', 'rrw_deg_h_rt_h', 'arw_deg_rt_h']) {
    form.querySelector(`[data-key="${key}"]`).addEventListener('input', liveUpdate);
  }
  const params = new URLSearchParams(location.search);
  paramsToForm(form, params);
  showMatchingPreset();
  form.addEventListener('submit', (ev) => { ev.preventDefault(); runForm(); });

  const cancelButton = document.getElementById('cancel');
  const progress = document.getElementById('progress');
  cancelButton.addEventListener('click', () => cancel('main'));
  onBusy((busy) => {
    const on = busy.includes('main');
    cancelButton.hidden = !on;
    progress.hidden = !on;
  });

  const csvButton = document.getElementById('export-csv');
  csvButton.addEventListener('click', async () => {
    if (!lastConfig) return;
    say('Writing CSV…');
    try {
      const { text, sha256 } = await run({ kind: 'csv', config: lastConfig });
      document.getElementById('csv-sha256').textContent = sha256;
      download('gyroarray-run.csv', text, 'text/csv');
      say(`CSV written (${formatNumber(text.length / 1e6, 3)} MB).`);
    } catch (e) {
      if (!e.cancelled) say('CSV export failed: ' + e.message, true);
    }
  });
  document.getElementById('export-config').addEventListener('click', () => {
    const json = validatedConfig();
    if (json) download('gyroarray-config.json', JSON.stringify(JSON.parse(json), null, 2) + '\n', 'application/json');
  });
  // A link with keys the form does not have would reopen another model: say why, run nothing.
  const stray = strayParamsConfig(form, params);
  const problem = stray && checkConfig(JSON.stringify(stray));
  if (problem) {
    const { field, message } = JSON.parse(problem);
    showError(form, field, message);
    say('Not run: this link sets ' + message, true);
    return Promise.resolve();
  }
  return runForm();
}
