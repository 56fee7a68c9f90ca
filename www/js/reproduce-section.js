// Section 8: one click per result of the paper, computed in the worker, shown beside the
// paper's numbers; Figures 2, 4 and 11 are drawn in their own sections. The results, their
// labels and Figure 4's settings come from the core.
import { formatDuration, reproductions } from '../pkg/gyroarray_web.js';
import { run } from './compute.js';
import { draw, table } from './render.js';
import { showFigure4 } from './theory-section.js';
import { drawnByPreset } from './stale.js';

export function setup() {
  const status = document.getElementById('paper-status');
  const labels = new Map(JSON.parse(reproductions()).map(({ name, label }) => [name, label]));
  for (const button of document.querySelectorAll('[data-preset]')) {
    const name = button.dataset.preset;
    const label = labels.get(name) ?? name;
    button.title = label;
    button.addEventListener('click', async () => {
      status.classList.remove('error');
      status.textContent = `Computing ${label}…`;
      const t0 = performance.now();
      try {
        const r = await run({ kind: 'reproduce', name }, 'paper');
        if (r.figure4) {
          const was = [document.getElementById('t-rhos').value, document.getElementById('t-nmax').value];
          showFigure4(r.figure4);
          document.getElementById('t-rhos').dispatchEvent(new Event('input', { bubbles: true }));
          const now = [document.getElementById('t-rhos').value, document.getElementById('t-nmax').value];
          const replaced = was[0] !== now[0] || was[1] !== now[1];
          status.textContent = `${label}, drawn in section 4.` + (replaced
            ? ` Its ρ list and largest N replaced yours (ρ ${was[0]}; largest N ${was[1]}).` : '');
          return;
        }
        for (const [id, spec] of Object.entries(r.charts ?? {})) {
          draw(id, spec);
          drawnByPreset(id, `Drawn by section 8's “${label}” button for the paper's settings (${r.table?.caption ?? 'see section 8'}), not section 1's; the gain table of this section is for section 1's settings. Changing section 1 or re-running draws section 1's again.`);
        }
        table(name, r.table);
        // A result drawn in another section is scrolled to (its own chart, of those drawn) and
        // named; a table is shown here.
        const ids = Object.keys(r.charts ?? {});
        const chart = document.getElementById(ids.includes(name) ? name : ids[0])?.closest('figure');
        const where = chart?.closest('section')?.querySelector('h2')?.textContent;
        status.textContent = `${label}, computed in ${formatDuration(performance.now() - t0)}` + (where ? `, drawn in section “${where}”.` : '.');
        (chart ?? document.querySelector(`table[data-result="${name}"]`))?.scrollIntoView({ block: chart ? 'center' : 'nearest' });
      } catch (e) {
        if (e.cancelled) return;
        status.classList.add('error');
        status.textContent = `${label} failed: ${e.message}`;
      }
    });
  }
}
