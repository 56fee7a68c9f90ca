// Section 1: the model form, the simulation and Figure 5(a).
import { checkConfig, drawTimeseries, presetConfig, presetNames } from '../pkg/gyroarray_web.js';
import { clearErrors, formToParams, paramsToForm, readConfig, showError, showInputFields, writeForm } from './state.js';
import { run } from './compute.js';

const PRESET_LABELS = {
  'table1-rho0': 'Table 1, ρ = 0',
  'table1-rho0.2': 'Table 1, ρ = 0.2',
  'table1-rho-0.13': 'Table 1, ρ = −0.130',
  'table1-rho-0.142': 'Table 1, ρ = −0.142',
  experiment: 'Experiment: 4 gyros, Table 2 correlations',
};

function download(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

export function setup() {
  const form = document.getElementById('sim-form');
  const status = document.getElementById('sim-status');
  const canvas = document.getElementById('fig5a');
  const csvButton = document.getElementById('export-csv');
  const presetSelect = document.getElementById('preset');
  let lastConfig = null;

  const say = (text, isError = false) => {
    status.textContent = text;
    status.classList.toggle('error', isError);
  };

  for (const name of presetNames()) {
    presetSelect.append(new Option(PRESET_LABELS[name] ?? name, name));
  }
  presetSelect.addEventListener('change', () => {
    if (!presetSelect.value) return;
    writeForm(form, JSON.parse(presetConfig(presetSelect.value)));
    clearErrors(form);
    form.requestSubmit();
  });
  form.querySelector('[data-key="input.kind"]').addEventListener('change', () => showInputFields(form));
  paramsToForm(form, new URLSearchParams(location.search));

  // Returns the config JSON when valid; otherwise shows the message by its field.
  const validated = () => {
    clearErrors(form);
    const json = JSON.stringify(readConfig(form));
    const problem = checkConfig(json);
    if (problem) {
      const { field, message } = JSON.parse(problem);
      showError(form, field, message);
      say('Not simulated: ' + message, true);
      return null;
    }
    return json;
  };

  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    const json = validated();
    if (!json) return;
    say('Simulating…');
    const t0 = performance.now();
    try {
      const r = await run({ kind: 'simulate', config: json });
      const ms = performance.now() - t0;
      const gyros = Array.from({ length: r.gyros }, (_, i) => `gyro ${i + 1}`);
      drawTimeseries(canvas, 'Component gyro outputs', 0, 1 / r.rate, r.data, gyros, gyros.map(() => 'gyro'));
      lastConfig = json;
      // The link to this exact run (same seed, same numbers).
      history.replaceState(null, '', '?' + formToParams(form).toString() + location.hash);
      csvButton.disabled = false;
      document.getElementById('csv-sha256').textContent = '—';
      say(`Simulated ${r.gyros} gyros × ${r.samples.toLocaleString('en')} samples at ${r.rate} Hz in ${ms.toFixed(0)} ms.`);
      canvas.dataset.drawn = 'true';
    } catch (e) {
      if (!e.cancelled) say('Simulation failed: ' + e.message, true);
    }
  });

  csvButton.addEventListener('click', async () => {
    if (!lastConfig) return;
    say('Writing CSV…');
    try {
      const { text, sha256 } = await run({ kind: 'csv', config: lastConfig });
      document.getElementById('csv-sha256').textContent = sha256;
      download('gyroarray-run.csv', text, 'text/csv');
      say(`CSV written (${(text.length / 1e6).toFixed(1)} MB).`);
    } catch (e) {
      if (!e.cancelled) say('CSV export failed: ' + e.message, true);
    }
  });

  document.getElementById('export-config').addEventListener('click', () => {
    const json = validated();
    if (json) download('gyroarray-config.json', JSON.stringify(JSON.parse(json), null, 2) + '\n', 'application/json');
  });

  form.requestSubmit();
}
