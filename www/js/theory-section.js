// Section 4: Figure 4 (runs on the main thread: it is a closed form) and the
// "N gyros as good as M uncorrelated ones" question, N from section 1's form. The formulas,
// their bounds, the wording of the answer and Figure 4's settings are the core's.
import { equivalentRho, figure4, reproduce } from '../pkg/gyroarray_web.js';
import { draw, table } from './render.js';
import { onRun } from './sim-section.js';
import { typed } from './state.js';

function numbers(text) {
  return text.split(/[\s,;]+/).filter(Boolean).map(Number);
}

function fieldError(form, key, message) {
  form.querySelector(`[data-err="${key}"]`).textContent = message;
}

function drawFigure4(form) {
  const rhos = numbers(form.querySelector('#t-rhos').value);
  const nText = form.querySelector('#t-nmax').value.trim();
  try {
    const v = JSON.parse(figure4(rhos, nText === '' ? NaN : Number(nText)));
    draw('fig4', v.chart);
    table('fig4', v.table);
  } catch (e) {
    // The core's refusal beside the input its kind names (`rhos` or `n_max`).
    fieldError(form, e.kind ?? 'rhos', e.message);
  }
}

/** Answers "N gyros with which ρ are as good as M uncorrelated ones?" (eq. 27, in the core). */
function answerEquivalent(form) {
  const answer = document.getElementById('theory-answer');
  delete answer.dataset.rho;
  const m = typed(form, 'm', form.querySelector('#t-m'));
  if (m === undefined) {
    answer.textContent = '';
    return;
  }
  const nText = document.querySelector('#sim-form [data-key="gyros"]').value.trim();
  const { rho, text } = JSON.parse(equivalentRho(nText === '' ? NaN : Number(nText), m));
  if (rho !== null) answer.dataset.rho = String(rho);
  answer.textContent = text;
}

function update(form) {
  for (const el of form.querySelectorAll('[data-err]')) el.textContent = '';
  drawFigure4(form);
  answerEquivalent(form);
}

/** Sets Figure 4's form to `{rhos, n_max}` and draws it. */
export function showFigure4({ rhos, n_max: nMax }) {
  const form = document.getElementById('theory-form');
  form.querySelector('#t-rhos').value = rhos.join(', ');
  form.querySelector('#t-nmax').value = String(nMax);
  update(form);
  document.getElementById('fig4').scrollIntoView({ block: 'center' });
}

export function setup() {
  const form = document.getElementById('theory-form');
  const { figure4: paper } = JSON.parse(reproduce('fig4'));
  form.querySelector('#t-rhos').value = paper.rhos.join(', ');
  form.querySelector('#t-nmax').value = String(paper.n_max);
  form.addEventListener('input', () => update(form));
  form.addEventListener('submit', (ev) => ev.preventDefault());
  // N follows section 1: as it is typed, and after a run (a preset or a shared link sets it).
  document.querySelector('#sim-form [data-key="gyros"]').addEventListener('input', () => answerEquivalent(form));
  onRun(() => answerEquivalent(form));
  update(form);
}
