// Section 8: one click per result of the paper, computed in the worker, shown beside the
// paper's numbers; Figures 2, 4 and 11 are drawn in their own sections.
import { run } from './compute.js';
import { draw, table } from './render.js';

const LABELS = { table1: 'Table 1', fig2: 'Figure 2', fig4: 'Figure 4', 'tables2-4': 'Tables 2–4', table5: 'Table 5', fig11: 'Figure 11' };

function figure4() {
  const form = document.getElementById('theory-form');
  form.querySelector('#t-rhos').value = '-0.1, -0.05, 0, 0.1, 0.3';
  form.querySelector('#t-nmax').value = '20';
  form.dispatchEvent(new Event('input'));
  document.getElementById('fig4').scrollIntoView({ block: 'center' });
}

export function setup() {
  const status = document.getElementById('paper-status');
  for (const button of document.querySelectorAll('[data-preset]')) {
    button.addEventListener('click', async () => {
      const name = button.dataset.preset;
      if (name === 'fig4') {
        figure4();
        status.textContent = 'Figure 4 is drawn in section 4.';
        return;
      }
      status.classList.remove('error');
      status.textContent = `Computing ${LABELS[name]}…`;
      const t0 = performance.now();
      try {
        const r = await run({ kind: 'reproduce', name }, 'paper');
        for (const [id, spec] of Object.entries(r.charts ?? {})) draw(id, spec);
        table(name, r.table);
        status.textContent = `${LABELS[name]} computed in ${(performance.now() - t0).toFixed(0)} ms.`;
      } catch (e) {
        if (e.cancelled) return;
        status.classList.add('error');
        status.textContent = `${LABELS[name]} failed: ${e.message}`;
      }
    });
  }
}
