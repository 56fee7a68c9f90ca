// Section 8's exercises. Each one is built from the core's catalogue; its question, fields,
// hints and worked answer come from the core's answer for section 1's current settings
// (recomputed as they change), and Check sends the typed responses with that answer back to
// the core, which gives the verdict. The Monte Carlo and the real log are answered by the
// worker, on demand. The "new seed" button draws a seed for a student's own record.
import { exerciseAnswer, exerciseCheck, exercises, newSeed } from '../pkg/gyroarray_web.js';
import { run } from './compute.js';
import { printButton } from './print.js';
import { table, whenNear } from './render.js';
import { computed } from './stale.js';
import { formToParams, readConfig } from './state.js';
import { runForm } from './sim-section.js';
import { exerciseFromHash, setExerciseHash, withPageParams } from './url-state.js';

const form = document.getElementById('sim-form');
const SAMPLE = { url: 'data/px4-sensor-combined-gyro.csv', name: 'px4-sensor-combined-gyro.csv' };

// name -> { info, el, answer (JSON text), key (the settings it was computed for) }
const items = new Map();

const settingsKey = () => JSON.stringify(readConfig(form));
const runsValue = () => Number(document.getElementById('mc-runs').value.trim() || '20');

function make(tag, props = {}, ...children) {
  const el = Object.assign(document.createElement(tag), props);
  el.append(...children);
  return el;
}

function build(info, index) {
  const id = `ex-${info.name}`;
  const el = make('article', { className: 'exercise', id, tabIndex: -1 });
  el.dataset.exercise = info.name;
  el.setAttribute('aria-labelledby', `${id}-title`);
  const meta = make('p', { className: 'ex-meta' },
    make('span', { className: 'ex-goal' }, make('strong', { textContent: 'Goal: ' }), info.goal),
    make('span', { className: 'ex-time', textContent: `About ${info.minutes} min` }));
  const question = make('p', { className: 'ex-question' });
  const fields = make('div', { className: 'ex-fields' });
  const check = make('button', { type: 'submit', textContent: 'Check', className: 'ex-check' });
  const actions = make('div', { className: 'actions' }, check);
  if (info.source === 'log') {
    actions.prepend(make('button', { type: 'button', className: 'ex-sample', textContent: 'Load the sample log into section 2' }));
  }
  if (info.source === 'monte-carlo') {
    actions.prepend(make('button', { type: 'button', className: 'ex-run-mc', textContent: 'Run the Monte Carlo for this exercise' }));
  }
  const teacher = make('button', { type: 'button', className: 'ex-teacher', textContent: 'Teacher’s link to this exercise' });
  actions.append(teacher, printButton('Print this exercise', `[data-exercise="${info.name}"]`));
  const exForm = make('form', { className: 'ex-form', noValidate: true }, fields, actions);
  exForm.setAttribute('aria-label', `Answer to exercise ${index + 1}`);
  const link = make('p', { className: 'ex-link', hidden: true });
  const verdict = make('p', { className: 'ex-verdict', role: 'status' });
  verdict.setAttribute('aria-live', 'polite');
  const steps = make('ol', { className: 'ex-steps' });
  const worked = make('details', { className: 'ex-worked' }, make('summary', { textContent: 'Worked answer' }), steps);
  el.append(make('h4', { id: `${id}-title`, textContent: `${index + 1}. ${info.title}` }), meta, question, exForm, link, verdict, worked);

  exForm.addEventListener('submit', (ev) => { ev.preventDefault(); checkItem(info.name); });
  teacher.addEventListener('click', () => showTeacherLink(info.name));
  el.querySelector('.ex-sample')?.addEventListener('click', () => loadSample(info.name));
  el.querySelector('.ex-run-mc')?.addEventListener('click', () => prepare(info.name));
  el.addEventListener('focusin', () => setExerciseHash(info.name));
  if (info.preview) {
    question.textContent = info.preview.question;
    fields.replaceChildren(...info.preview.parts.map((f) => field(info.name, f)));
    fields.dataset.keys = fieldKeys(info.preview.parts);
    steps.replaceChildren(...info.preview.steps.map((s) => make('li', { textContent: s })));
  }
  return el;
}

/** Shows `answer` (an object) in exercise `name`: question, fields (typed values kept by
 * key), worked steps. */
function show(name, answerJson) {
  const it = items.get(name);
  const a = JSON.parse(answerJson);
  const same = it.answer === answerJson;
  it.answer = answerJson;
  const el = it.el;
  el.querySelector('.ex-question').textContent = a.question;
  const fields = el.querySelector('.ex-fields');
  const keys = fieldKeys(a.parts);
  if (fields.dataset.keys !== keys) {
    const kept = responses(name);
    fields.replaceChildren(...a.parts.map((p) => field(name, p, kept[p.key])));
    fields.dataset.keys = keys;
  }
  el.querySelector('.ex-steps').replaceChildren(...a.steps.map((s) => make('li', { textContent: s })));
  el.dataset.ready = 'true';
  // A verdict given for an answer the new settings change no longer holds.
  if (el.dataset.verdict && !same) {
    delete el.dataset.verdict;
    say(name, 'Section 1 has changed since your last check: check again.');
    for (const input of el.querySelectorAll('[aria-invalid]')) input.removeAttribute('aria-invalid');
  }
}

const fieldKeys = (fields) => fields.map((f) => f.key + ':' + f.label).join('|');

/** The input of a field (a part of an answer, or of a preview), holding `value`. */
function field(name, f, value) {
  const id = `ex-${name}-${f.key}`;
  if (f.input.kind === 'choice') {
    const set = make('fieldset', { className: 'ex-choice' }, make('legend', { textContent: f.label }));
    for (const o of f.input.options) {
      const radio = make('input', { type: 'radio', name: id, value: o.name, checked: value === o.name });
      radio.dataset.part = f.key;
      set.append(make('label', {}, radio, ' ' + o.label));
    }
    return set;
  }
  const input = make('input', { id, inputMode: 'decimal', autocomplete: 'off', value: value ?? '' });
  input.dataset.part = f.key;
  return make('div', { className: 'field' }, make('label', { htmlFor: id, textContent: f.label }), input);
}

/** What the student has typed or picked in exercise `name`, by part key. */
function responses(name) {
  const out = {};
  for (const el of items.get(name).el.querySelectorAll('[data-part]')) {
    if (el.type === 'radio') { if (el.checked) out[el.dataset.part] = el.value; } else out[el.dataset.part] = el.value;
  }
  return out;
}

function say(name, text, cls = '') {
  const v = items.get(name).el.querySelector('.ex-verdict');
  v.textContent = text;
  v.className = 'ex-verdict ' + cls;
}

/** Recomputes the theory exercises' answers for section 1's settings, each once near the screen. */
function refresh() {
  for (const [name, it] of items) {
    if (it.info.source === 'settings') whenNear(it.el, () => answer(name));
    // The worker's answer was for other settings: Check recomputes it.
    else if (it.answer && it.key !== settingsKey()) it.stale = true;
  }
}

function answer(name) {
  const it = items.get(name);
  const key = settingsKey();
  if (it.key === key) return;
  try {
    show(name, exerciseAnswer(name, key));
    it.key = key;
    it.el.querySelector('.ex-question').classList.remove('error');
  } catch (e) {
    it.answer = null;
    it.key = null;
    const q = it.el.querySelector('.ex-question');
    q.textContent = 'Not available for section 1’s settings: ' + (e instanceof Error ? e.message : String(e));
    q.classList.add('error');
  }
}

let refreshTimer = null;
function scheduleRefresh() {
  clearTimeout(refreshTimer);
  refreshTimer = setTimeout(refresh, 120);
}

async function sampleBytes() {
  const r = await fetch(SAMPLE.url);
  if (!r.ok) throw new Error(`the sample log could not be fetched (${r.status})`);
  return new Uint8Array(await r.arrayBuffer());
}

/** Computes a worker exercise's answer for the current settings. */
async function prepare(name) {
  const it = items.get(name);
  const key = settingsKey();
  say(name, it.info.source === 'log' ? 'Reading and analysing the sample log…' : `Running the Monte Carlo (${runsValue()} runs)…`, 'busy');
  try {
    if (it.info.source === 'log') {
      const bytes = await sampleBytes();
      const qText = form.querySelector('[data-key="filter.sqrt_q_omega_deg_h_rt_s"]').value.trim();
      const sqrtQ = qText === '' ? undefined : Number(qText); // empty: the core's default
      show(name, JSON.stringify(await run({ kind: 'exerciseLog', bytes, file: SAMPLE.name, sqrtQ }, 'exercise', [bytes.buffer])));
    } else {
      const r = await run({ kind: 'exerciseSpread', config: key, runs: runsValue() }, 'exercise');
      table('monte-carlo', r.table);
      computed(['monte-carlo'], key);
      show(name, JSON.stringify(r.answer));
    }
    it.key = key;
    it.stale = false;
    say(name, 'Ready: answer the questions above, then press Check.');
    return true;
  } catch (e) {
    if (!e.cancelled) say(name, 'Could not compute the answer: ' + e.message, 'error');
    return false;
  }
}

async function checkItem(name) {
  const it = items.get(name);
  if (it.info.source !== 'settings' && (!it.answer || it.stale)) {
    if (!await prepare(name)) return;
    if (Object.values(responses(name)).every((v) => v.trim() === '')) return;
  }
  if (it.info.source === 'settings') answer(name);
  if (!it.answer) return;
  try {
    const v = JSON.parse(exerciseCheck(it.answer, JSON.stringify(responses(name))));
    say(name, v.text, v.right ? 'right' : 'not-yet');
    it.el.dataset.verdict = v.right ? 'right' : 'not-yet';
    for (const p of v.parts) {
      for (const input of it.el.querySelectorAll(`[data-part="${CSS.escape(p.key)}"]`)) {
        if (input.type !== 'radio') input.setAttribute('aria-invalid', String(!p.right));
      }
    }
  } catch (e) {
    say(name, 'Could not check: ' + (e instanceof Error ? e.message : String(e)), 'error');
  }
}

/** One click: the sample log into section 2 (as if chosen there), and this exercise's answer. */
async function loadSample(name) {
  try {
    const bytes = await sampleBytes();
    const input = document.getElementById('data-file');
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], SAMPLE.name, { type: 'text/csv' }));
    input.files = dt.files;
    input.dispatchEvent(new Event('change', { bubbles: true }));
  } catch (e) {
    say(name, 'Could not load the sample: ' + e.message, 'error');
    return;
  }
  await prepare(name);
}

/** The link that opens exercise `name` with section 1's current settings. */
export function teacherUrl(name) {
  const params = withPageParams(formToParams(form));
  return `${location.origin}${location.pathname}?${params.toString()}#ex=${encodeURIComponent(name)}`;
}

function showTeacherLink(name) {
  const p = items.get(name).el.querySelector('.ex-link');
  const url = teacherUrl(name);
  p.replaceChildren('Opens this exercise with section 1’s current settings (seed included): ', make('a', { href: url, textContent: url }));
  p.hidden = false;
  navigator.clipboard?.writeText(url).catch(() => {});
}

/** Scrolls to exercise `name`, marks it as the one opened, and focuses it (answered at once). */
export function openExercise(name) {
  const it = items.get(name);
  if (!it) return false;
  if (it.info.source === 'settings') answer(name);
  for (const other of items.values()) other.el.classList.remove('current');
  it.el.classList.add('current');
  it.el.scrollIntoView({ block: 'start' });
  it.el.focus({ preventScroll: true });
  return true;
}

function showSeed() {
  document.getElementById('seed-shown').textContent = `Your record’s seed: ${form.querySelector('[data-key="seed"]').value.trim() || '0'}`;
}

/** Draws a seed of one's own (the browser's random source, through the core's glue), puts it
 * in section 1 and in the URL, and runs the record. */
async function freshSeed() {
  let seed;
  try {
    seed = newSeed();
  } catch (e) {
    document.getElementById('seed-shown').textContent = 'No seed: ' + (e instanceof Error ? e.message : String(e));
    return;
  }
  const el = form.querySelector('[data-key="seed"]');
  el.value = String(seed);
  el.dispatchEvent(new Event('input', { bubbles: true }));
  history.replaceState(null, '', '?' + withPageParams(formToParams(form)).toString() + location.hash);
  showSeed();
  await runForm();
}

export function setup() {
  const holder = document.getElementById('exercises');
  JSON.parse(exercises()).forEach((info, i) => {
    const el = build(info, i);
    items.set(info.name, { info, el, answer: null, key: null, stale: false });
    holder.append(el);
  });
  refresh();
  showSeed();
  form.addEventListener('input', () => { scheduleRefresh(); showSeed(); });
  document.getElementById('new-seed').addEventListener('click', freshSeed);
  const name = exerciseFromHash();
  if (name && !openExercise(name)) {
    document.getElementById('exercises-status').textContent = `This link names an exercise “${name}” the page does not have; the exercises are listed below.`;
  }
}
