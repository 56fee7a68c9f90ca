// Section 4's record-length planner: section 1's model, a term, a standard error and a τ range
// in; the core's plan of every output (length, predicted error, how, notes, its table) out.
// The terms and the words are the core's.
import { planRecord, planTerms } from '../pkg/gyroarray_web.js';
import { table } from './render.js';
import { typed } from './state.js';
import { validatedConfig } from './sim-section.js';

function answer(form) {
  const out = document.getElementById('plan-answer');
  const notes = document.getElementById('plan-notes');
  notes.replaceChildren();
  out.classList.remove('error');
  delete out.dataset.durationS;
  const precision = typed(form, 'precision', form.querySelector('#plan-precision'));
  // The τ range the noise terms are to be fitted over; empty ends are open.
  const tau = ['tau_min', 'tau_max'].map((k) => typed(form, k, form.querySelector(`#plan-${k.replace('_', '-')}`)));
  if ([precision, ...tau].includes(undefined)) {
    out.textContent = '';
    return;
  }
  const config = validatedConfig();
  if (config === null) {
    out.textContent = 'Section 1\'s model has an error: fix it there first.';
    out.classList.add('error');
    return;
  }
  try {
    const p = JSON.parse(planRecord(config, form.querySelector('#plan-term').value, precision, ...tau));
    out.textContent = p.text;
    table('plan', p.table);
    if (p.duration_s !== null) out.dataset.durationS = String(p.duration_s);
    const own = p.outputs.flatMap((o) => o.notes.map((n) => `${o.output}: ${n}`));
    for (const n of [`How: ${p.basis}.`, ...p.notes, ...own]) {
      const li = document.createElement('li');
      li.textContent = n;
      notes.append(li);
    }
  } catch (e) {
    table('plan', null);
    out.textContent = 'Not possible: ' + (e instanceof Error ? e.message : String(e));
    out.classList.add('error');
  }
}

/** Fills the term menu from the core and answers on submit. */
export function setup() {
  const form = document.getElementById('plan-form');
  const select = form.querySelector('#plan-term');
  for (const { name, label } of JSON.parse(planTerms())) {
    const o = document.createElement('option');
    o.value = name;
    o.textContent = label;
    select.append(o);
  }
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    answer(form);
  });
}
