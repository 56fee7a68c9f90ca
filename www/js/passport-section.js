// The units passport under the noise terms: the run's noise model (or a datasheet's) as a
// table of terms, a table of each tool's fields, one download per tool, and the datasheet's
// Allan curve over the record's. The module computes everything (passportView); this file
// reads the forms, shows what comes back and offers the files.
import { passportView, readInput } from '../pkg/gyroarray_web.js';
import { download, draw, table } from './render.js';

const CHARTS = ['passport-gyro', 'passport-accel'];
// The run's passport source (the view's `passport`), and the datasheet as last submitted
// (JSON text), or null.
let source = null;
let datasheet = null;

/** The datasheet form as a datasheet file's JSON (the format `gyroarray export --datasheet`
 * reads), or null when no figure is typed. Every figure goes in as typed: the module reads
 * the number and the unit and names the field it cannot read. */
function datasheetJson() {
  const form = document.getElementById('datasheet-form');
  const d = {};
  const name = form.querySelector('#ds-name').value.trim();
  if (name) d.name = name;
  const asNumber = (text) => (text !== '' && Number.isFinite(Number(text)) ? Number(text) : text);
  const rate = form.querySelector('#ds-rate').value.trim();
  if (rate) d.rate_hz = asNumber(rate);
  for (const input of form.querySelectorAll('[data-ds]')) {
    const text = input.value.trim();
    if (!text) continue;
    const [sensor, key] = input.dataset.ds.split('.');
    d[sensor] ??= {};
    d[sensor][key] = key === 'bias_instability_tau_s' ? asNumber(text) : text;
  }
  return d.gyro || d.accel ? JSON.stringify(d) : null;
}

/** The number typed in `id` as the core reads input `kind`: null when empty, or undefined
 * (and the core's message) when it is not a number. */
function typedNumber(id, kind, errors) {
  try {
    return readInput(kind, document.getElementById(id).value) ?? null;
  } catch (e) {
    errors.push({ field: kind, message: e.message });
    return undefined;
  }
}

function showErrors(errors) {
  const root = document.getElementById('passport');
  for (const el of root.querySelectorAll('[data-err]')) el.textContent = '';
  for (const el of root.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
  for (const { field, message } of errors) {
    const slot = root.querySelector(`[data-err="${CSS.escape(field)}"]`) ?? root.querySelector('[data-err="datasheet"]');
    slot.textContent = slot.textContent ? `${slot.textContent} ${message}` : message;
    slot.closest('.field')?.querySelector('input')?.setAttribute('aria-invalid', 'true');
  }
}

// The files the buttons offer, by id. A button reads its file when clicked, and the buttons
// are rebuilt only when the list of files changes: a click that first ends an edit (its
// change recomputes the passport) still lands on the same button.
const files = new Map();

function showDownloads(list) {
  files.clear();
  for (const d of list) files.set(d.id, d);
  const box = document.getElementById('passport-downloads');
  const ids = list.map((d) => d.id).join();
  if (box.dataset.ids === ids) {
    for (const d of list) {
      const li = box.querySelector(`[data-download="${d.id}"]`).parentElement;
      li.querySelector('button').textContent = d.label;
      li.querySelector('.hint').textContent = d.about;
    }
    return;
  }
  box.dataset.ids = ids;
  box.replaceChildren(...list.map((d) => {
    const li = document.createElement('li');
    const b = Object.assign(document.createElement('button'), { type: 'button', textContent: d.label });
    b.dataset.download = d.id;
    b.addEventListener('click', () => {
      const f = files.get(d.id);
      if (f) download(f.file, f.text, f.mime);
    });
    li.append(b, Object.assign(document.createElement('span'), { className: 'hint', textContent: d.about }));
    return li;
  }));
}

// The record's gyro outputs, rebuilt when the list changes.
function showGyros(labels, chosen) {
  const select = document.getElementById('passport-output');
  if (select.dataset.labels !== labels.join('\n')) {
    select.dataset.labels = labels.join('\n');
    select.replaceChildren(...labels.map((l, i) => new Option(l, String(i))));
  }
  select.value = String(chosen);
}

function showCharts(charts) {
  for (const id of CHARTS) {
    if (charts[id]) { draw(id, charts[id]); continue; }
    const canvas = document.getElementById(id);
    canvas.getContext('2d').clearRect(0, 0, canvas.width, canvas.height);
    delete canvas.dataset.drawn;
    canvas.closest('figure').hidden = true;
  }
}

/** Recomputes the passport for the form's choices and shows it. */
function refresh() {
  if (!source) return;
  const errors = [];
  const rate = typedNumber('passport-rate', 'rate', errors);
  const level = typedNumber('passport-conservative', 'conservative', errors);
  const options = {
    show: document.getElementById('passport-show').value,
    datasheet,
    rate_hz: rate ?? null,
    conservative: level ?? null,
    gyro: Number(document.getElementById('passport-output').value) || 0,
  };
  const status = document.getElementById('passport-status');
  let v;
  try {
    v = JSON.parse(passportView(JSON.stringify(source), JSON.stringify(options)));
  } catch (e) {
    status.classList.add('error');
    status.textContent = `The passport could not be made: ${e.message}`;
    return;
  }
  errors.push(...v.errors);
  showErrors(errors);
  showGyros(v.gyros, v.gyro);
  table('passport', v.terms);
  table('passport-tools', v.tools);
  showDownloads(v.downloads);
  showCharts(v.charts);
  document.getElementById('passport-notes').replaceChildren(
    ...v.caveats.map((c) => Object.assign(document.createElement('li'), { textContent: c })));
  // The choice shows what is shown: the record's passport while the datasheet is not valid.
  document.getElementById('passport-show').value = v.shown;
  status.dataset.shown = v.shown;
  status.classList.toggle('error', errors.length > 0);
  const what = v.passport ? `Passport of the terms ${v.passport.origin}.` : 'No passport for this record.';
  status.textContent = errors.length
    ? `${what} Not used: ${errors.map((e) => e.message).join('; ')}.`
    : what;
}

/** Shows the passport of a run's view (`v.passport`), of its first gyro output. */
export function showPassport(passportSource) {
  source = passportSource;
  document.getElementById('passport-output').value = '0';
  refresh();
}

export function setup() {
  const form = document.getElementById('passport-form');
  form.addEventListener('submit', (ev) => { ev.preventDefault(); refresh(); });
  for (const el of form.querySelectorAll('input, select')) el.addEventListener('change', refresh);
  const sheet = document.getElementById('datasheet-form');
  sheet.addEventListener('submit', (ev) => {
    ev.preventDefault();
    datasheet = datasheetJson();
    document.getElementById('passport-show').value = 'datasheet';
    refresh();
  });
  document.getElementById('datasheet-clear').addEventListener('click', () => {
    sheet.reset();
    datasheet = null;
    document.getElementById('passport-show').value = 'record';
    refresh();
  });
}
