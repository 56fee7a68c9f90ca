// Section 2: a user's own file, analysed by the same sections as a simulation. The file is
// read here and handed to the worker; nothing is sent anywhere.
import { formatDuration, formatNumber } from '../pkg/gyroarray_web.js';
import { cancel, run } from './compute.js';
import { table } from './render.js';
import { showAnalysis } from './sim-section.js';
import { showResolution } from './model-section.js';
import { typed } from './state.js';

let file = null;
// The channels of the file last read, as the core listed them; null until a file is read.
let found = null;
// The IMU topics of a bag that needed a choice, and the choice the channels were read with.
let topics = null;
let topicsRead = '';
// Whether the rate field was typed in since the last analysis used it: a rate typed before a
// file is taken is that file's; one an earlier file was analysed with is not.
let rateTyped = false;
// The file analysis running, or null: Cancel stops it.
let reading = null;

async function analyse(form, status) {
  rateTyped = false;
  const rate = typed(form, 'sample_rate', form.querySelector('#data-rate'));
  const qText = document.querySelector('[data-key="filter.sqrt_q_omega_deg_h_rt_s"]').value.trim();
  const sqrtQ = qText === '' ? undefined : Number(qText); // empty: the core's default
  const rrw = typed(form, 'rrw', form.querySelector('#data-rrw'));
  const tau = {
    tau_min: typed(form, 'tau_min', form.querySelector('#data-tau-min')),
    tau_max: typed(form, 'tau_max', form.querySelector('#data-tau-max')),
  };
  if ([rate, rrw, tau.tau_min, tau.tau_max].includes(undefined)) return;
  let chosenTopics = '';
  if (topics) {
    chosenTopics = [...form.querySelectorAll('#data-topics input:checked')].map((c) => c.value).join(',');
    if (chosenTopics === '') {
      status.classList.add('error');
      status.textContent = `${file.name}: tick at least one IMU topic (the results shown before are kept).`;
      return;
    }
  }
  // The ticked channels by number (names may hold commas); the core's default before the
  // first read of a file, or of other topics.
  let columns = '';
  if (found && chosenTopics === topicsRead) {
    const ticked = [...form.querySelectorAll('#data-channels input:checked')].map((c) => c.value);
    if (ticked.length === 0) {
      status.classList.add('error');
      status.textContent = `${file.name}: tick at least one gyro channel (the results shown before are kept).`;
      return;
    }
    columns = ticked.join(',');
  }
  const units = form.querySelector('#data-units').value;
  status.classList.remove('error');
  status.textContent = `Reading and analysing ${file.name}…`;
  const bar = document.getElementById('data-progress');
  const onProgress = ({ fraction, words }) => {
    bar.hidden = false;
    if (fraction === null) bar.removeAttribute('value'); else bar.value = fraction;
    status.textContent = `${file.name}: ${words}…`;
  };
  const job = { kind: 'file', file };
  reading = job;
  document.getElementById('data-cancel').hidden = false;
  const t0 = performance.now();
  try {
    const options = { name: file.name, rate_hz: rate, drop_rows: form.querySelector('#data-drop').checked, sqrt_q_omega: sqrtQ, columns, units, typed_rrw: rrw, topics: chosenTopics, ...tau };
    // The worker reads the file a piece at a time; only the samples enter its memory.
    const r = await run({ ...job, options }, 'main', [], onProgress);
    status.dataset.wasmBytes = String(r.wasm_memory_bytes ?? '');
    if (r.choose_topics) {
      showTopics(form, r.choose_topics.topics);
      status.classList.add('error');
      status.textContent = `${file.name}: ${r.choose_topics.message}. Tick the IMU topics to read above and analyse again (the results shown before are kept).`;
      return;
    }
    topicsRead = chosenTopics;
    if (r.not_analysed) {
      // Not analysable as chosen (read, or refused at a line): the channels to untick, the
      // error and the notes.
      const f = r.not_analysed;
      showChannels(form, f.read, f.channels, f.rates);
      status.classList.add('error');
      const notes = f.notes.length ? ` ${f.notes.join('; ')}.` : '';
      status.textContent = `${file.name}: ${f.message}.${notes} Untick a channel in the list above, or change the options, and analyse again (the results shown before are kept).`;
      fieldError(form, f);
      return;
    }
    showAnalysis(r.view, `your file ${file.name}`);
    table('data-summary', r.summary);
    showResolution(r.view);
    showChannels(form, r.read, r.channels, r.rates);
    const rec = r.view.analysis.record;
    status.textContent = `Read ${rec.gyros} ${rec.gyros === 1 ? 'channel' : 'channels'} × ${formatNumber(rec.samples, 4)} samples and analysed them in ${formatDuration(performance.now() - t0)}.`;
  } catch (e) {
    if (e.cancelled) return; // cancelled, or superseded by a newer job, which reports for itself
    status.classList.add('error');
    status.textContent = `${file.name}: ${e.message} (the results shown before are kept).`;
    fieldError(form, e);
  } finally {
    if (reading === job) stopped();
  }
}

function stopped() {
  reading = null;
  document.getElementById('data-progress').hidden = true;
  document.getElementById('data-cancel').hidden = true;
}

// The core's message beside the input its kind names (the sample rate, a τ bound), if any;
// a file that needs a rate gets the rate field marked required and focused.
function fieldError(form, { kind, message }) {
  if (kind) form.querySelector(`[data-err="${kind}"]`).textContent = message;
  if (kind === 'sample_rate') {
    const rate = form.querySelector('#data-rate');
    rate.required = true;
    rate.setAttribute('aria-invalid', 'true');
    rate.focus();
  }
}

// A new file's rate is its own: unless typed for it, the field is emptied, so a file without
// a time column asks for its rate instead of taking the previous file's.
function forgetRate(form) {
  const rate = form.querySelector('#data-rate');
  rate.value = '';
  rate.required = false;
  rate.removeAttribute('aria-invalid');
  form.querySelector('[data-err="sample_rate"]').textContent = '';
}

// The channels found, one checkbox each (the gyros only), ticked as analysed; text from the
// file goes in as text.
function showChannels(form, read, words, rates) {
  found = read.channels;
  const box = form.querySelector('#data-channels');
  box.querySelectorAll('label').forEach((l) => l.remove());
  read.channels.forEach((c, i) => {
    const label = document.createElement('label');
    const tick = document.createElement('input');
    tick.type = 'checkbox';
    tick.value = String(c.number);
    tick.checked = c.chosen;
    tick.disabled = c.quantity === 'acceleration' || c.quantity === 'true_rate';
    // The rate as the summary's rate line writes it.
    const rate = rates[i] ? `, ${rates[i]} Hz` : '';
    label.append(tick, ` ${words[i]}${rate}`);
    box.append(label);
  });
  box.hidden = false;
}

// The IMU topics of a bag, one checkbox each, none ticked; names from the file go in as text.
function showTopics(form, list) {
  topics = list;
  const box = form.querySelector('#data-topics');
  box.querySelectorAll('label').forEach((l) => l.remove());
  for (const t of list) {
    const label = document.createElement('label');
    const tick = document.createElement('input');
    tick.type = 'checkbox';
    tick.value = t.name;
    const count = t.messages === null ? '' : ` (${formatNumber(t.messages, 4)} messages)`;
    label.append(tick, ` ${t.name}${count}`);
    box.append(label);
  }
  box.hidden = false;
}

async function fillUnits(select) {
  try {
    for (const u of await run({ kind: 'units' }, 'units')) {
      const o = document.createElement('option');
      o.value = u.name;
      o.textContent = u.label;
      select.append(o);
    }
  } catch (e) {
    if (!e.cancelled) select.title = e.message;
  }
}

export function setup() {
  const form = document.getElementById('data-form');
  const status = document.getElementById('data-status');
  const input = document.getElementById('data-file');
  const drop = document.getElementById('drop');
  const button = document.getElementById('data-analyse');
  const take = (f) => {
    if (!f) return;
    file = f;
    found = null;
    topics = null;
    topicsRead = '';
    form.querySelector('#data-channels').hidden = true;
    form.querySelector('#data-topics').hidden = true;
    if (!rateTyped) forgetRate(form);
    button.disabled = false;
    analyse(form, status);
  };
  form.querySelector('#data-rate').addEventListener('input', () => { rateTyped = true; });
  input.addEventListener('change', () => take(input.files[0]));
  drop.addEventListener('dragover', (ev) => { ev.preventDefault(); drop.classList.add('over'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', (ev) => {
    ev.preventDefault();
    drop.classList.remove('over');
    take(ev.dataTransfer.files[0]);
  });
  form.addEventListener('submit', (ev) => { ev.preventDefault(); if (file) analyse(form, status); });
  // Cancel ends the worker (a fresh one takes the next job); what the page shows stays.
  document.getElementById('data-cancel').addEventListener('click', () => {
    if (!reading) return;
    const { file: f } = reading;
    stopped();
    cancel('main');
    status.classList.add('error');
    status.textContent = `${f.name}: cancelled (the results shown before are kept).`;
  });
  fillUnits(form.querySelector('#data-units'));
}
