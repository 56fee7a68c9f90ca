// On a phone (390 × 844): every control is a tap target of at least 24 × 24 px (44 px high
// for the primary actions), and every chart of the first run is readable: each plotting area
// (the boxes the charts report in data-plots) at least 180 px tall and inside its canvas, no
// two pieces of text that the chart drew overlapping, none cut at the canvas's edge, and text
// covering at most a tenth of any plot. The text boxes are measured in the page: every
// fillText is recorded with its measured extent under the context's transform.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { drawn, drawnAll, launch, openPage, serve } from './harness.mjs';

let server, browser, page;
before(async () => {
  server = await serve();
  browser = await launch();
  await browser.context.addInitScript(() => {
    const ctx = CanvasRenderingContext2D.prototype;
    const { fillText, fillRect } = ctx;
    ctx.fillText = function (text, x, y, ...rest) {
      const m = this.measureText(text);
      const t = this.getTransform();
      const [l, r] = [x - m.actualBoundingBoxLeft, x + m.actualBoundingBoxRight];
      const [top, bottom] = [y - m.actualBoundingBoxAscent, y + m.actualBoundingBoxDescent];
      const corners = [[l, top], [r, top], [l, bottom], [r, bottom]].map(([a, b]) => [t.a * a + t.c * b + t.e, t.b * a + t.d * b + t.f]);
      const xs = corners.map((c) => c[0]);
      const ys = corners.map((c) => c[1]);
      (this.canvas.texts ??= []).push({ text: String(text), box: [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)] });
      return fillText.call(this, text, x, y, ...rest);
    };
    // A chart starts by filling its whole canvas: what was written before is gone.
    ctx.fillRect = function (x, y, w, h) {
      if (x <= 0 && y <= 0 && x + w >= this.canvas.width && y + h >= this.canvas.height) this.canvas.texts = [];
      return fillRect.call(this, x, y, w, h);
    };
  });
  ({ page } = await openPage(browser.context, server.url));
  await page.setViewportSize({ width: 390, height: 844 });
  await drawn(page, '#fig9', { timeout: 60000 });
  // Charts drawn at the first width are drawn again for the phone's 150 ms after the resize.
  await page.waitForTimeout(600);
  await drawnAll(page);
});
after(async () => {
  await browser?.close();
  server?.stop();
});

test('every control is at least 24 × 24 px at 390 px, the primary actions 44 px high', async () => {
  const small = await page.evaluate(() => {
    const out = [];
    for (const el of document.querySelectorAll('button, input, select, textarea, a[href], summary')) {
      // A visually hidden input (the file chooser) is tapped through its label.
      const target = getComputedStyle(el).opacity === '0' && el.labels?.length ? el.labels[0] : el;
      const r = target.getBoundingClientRect();
      if (r.width === 0 && r.height === 0) continue; // not shown
      const primary = el.matches('button[type="submit"], #start-paper, .ways a.buttonlike');
      if (r.width < 24 || r.height < (primary ? 44 : 24)) {
        out.push(`${el.tagName.toLowerCase()}${el.id ? '#' + el.id : ''} "${(el.textContent || el.getAttribute('aria-label') || el.type).trim().slice(0, 40)}" ${r.width.toFixed(1)} × ${r.height.toFixed(1)}`);
      }
    }
    return out;
  });
  assert.deepEqual(small, []);
});

test('at 390 px every plot is at least 180 px tall, and the text of the charts neither overlaps nor hides the plots', async () => {
  const charts = await page.$$eval('canvas[data-drawn="true"]', (cs) => cs.map((c) => ({
    id: c.id, kind: c.dataset.chart, w: c.width, h: c.height, plots: c.dataset.plots, texts: c.texts ?? [],
  })));
  assert.ok(charts.length >= 10, `${charts.length} charts drawn`);
  const problems = [];
  const overlap = (a, b) => Math.max(0, Math.min(a[2], b[2]) - Math.max(a[0], b[0])) * Math.max(0, Math.min(a[3], b[3]) - Math.max(a[1], b[1]));
  for (const c of charts) {
    assert.ok(c.w <= 390, `${c.id} is drawn ${c.w} px wide`);
    const n = c.plots.split(' ').map(Number);
    assert.ok(n.length >= 4 && n.length % 4 === 0, `${c.id}: plots "${c.plots}"`);
    const plots = Array.from({ length: n.length / 4 }, (_, i) => n.slice(4 * i, 4 * i + 4));
    for (const p of plots) {
      if (p[3] - p[1] < 180) problems.push(`${c.id}: a plot ${p[3] - p[1]} px tall`);
      if (p[0] < 0 || p[1] < 0 || p[2] > c.w || p[3] > c.h) problems.push(`${c.id}: plot [${p}] leaves its ${c.w}×${c.h} canvas`);
      // A heatmap's numbers, written in its cells, are its data.
      if (c.kind === 'heatmap') continue;
      const covered = c.texts.reduce((s, t) => s + overlap(t.box, p), 0);
      const share = covered / ((p[2] - p[0]) * (p[3] - p[1]));
      if (share > 0.1) problems.push(`${c.id}: text covers ${(100 * share).toFixed(0)} % of a plot`);
    }
    assert.ok(c.texts.length > 0, `${c.id}: no text recorded`);
    for (const [i, t] of c.texts.entries()) {
      const [x0, y0, x1, y1] = t.box;
      if (x0 < -1 || y0 < -1 || x1 > c.w + 1 || y1 > c.h + 1) problems.push(`${c.id}: "${t.text}" cut at the edge (${t.box.map(Math.round)})`);
      for (const u of c.texts.slice(i + 1)) {
        // Overlapping by more than a pixel's sliver in both directions.
        if (overlap(t.box, u.box) > 2 && Math.min(t.box[2], u.box[2]) - Math.max(t.box[0], u.box[0]) > 1
          && Math.min(t.box[3], u.box[3]) - Math.max(t.box[1], u.box[1]) > 1) problems.push(`${c.id}: "${t.text}" overlaps "${u.text}"`);
      }
    }
  }
  assert.deepEqual(problems, []);
});
