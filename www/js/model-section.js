// The identified model of every analysed channel, drawn over its data (section 5): for each
// channel a figure of the data's Allan curve with the fitted model and its band, one of the
// residuals in standard errors, the fit's verdict as the caption, and the numbers in a table.
// What a loaded log resolves (section 2) is the core planner's words.
import { draw, table } from './render.js';

/** Replaces the model figures with those of `view` (a run's page view). */
export function showModels(view) {
  const box = document.getElementById('model-fits');
  if (!box) return;
  box.replaceChildren();
  (view.model?.fits ?? []).forEach((f, i) => {
    const fig = document.createElement('figure');
    fig.className = 'model-fit';
    fig.dataset.chart = `model-fit-${i}`;
    fig.dataset.channel = f.name;
    const pair = document.createElement('div');
    pair.className = 'model-pair';
    const canvas = (id, label, h) => {
      const c = Object.assign(document.createElement('canvas'), { id, width: 960, height: h });
      c.setAttribute('aria-label', label);
      const wrap = document.createElement('div');
      wrap.append(c);
      pair.append(wrap);
      return c;
    };
    canvas(`model-fit-${i}`, `${f.name}: Allan deviation and the fitted model`, 440);
    canvas(`model-res-${i}`, `${f.name}: residuals of the fit in standard errors`, 300);
    const cap = Object.assign(document.createElement('figcaption'), { textContent: f.caption });
    cap.className = 'model-verdict';
    const details = document.createElement('details');
    details.append(Object.assign(document.createElement('summary'), { textContent: `${f.name}: the numbers` }));
    const t = document.createElement('table');
    // Not a `result` table: the chart's numbers, folded away with their own CSV button.
    t.className = 'model-numbers';
    t.dataset.result = `model-${i}`;
    details.append(t);
    fig.append(pair, cap, details);
    box.append(fig);
    draw(`model-fit-${i}`, f.fit);
    draw(`model-res-${i}`, f.residuals);
    table(`model-${i}`, f.table);
  });
}

/** Writes what the loaded log resolves under section 2 (empty for a simulated run). */
export function showResolution(view) {
  const list = document.getElementById('data-resolution');
  if (!list) return;
  const lines = view?.model?.resolution ?? [];
  const head = document.getElementById('data-resolution-title');
  if (head) {
    head.hidden = lines.length === 0;
    head.textContent = `What this log resolves (${view?.model?.resolution_of ?? ''}, by the planner of section 4):`;
  }
  list.replaceChildren(...lines.map((l) => Object.assign(document.createElement('li'), { textContent: l })));
}
