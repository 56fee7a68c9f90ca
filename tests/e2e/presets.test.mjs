// Every preset of the paper runs in the page and its table shows numbers within
// the tolerances the native tests use (core/src/reproduce tests).
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { drawn, inkedPixels, launch, openPage, screenshot, serve } from './harness.mjs';

let server, browser, page, problems;
before(async () => {
  server = await serve();
  browser = await launch();
  ({ page, problems } = await openPage(browser.context, server.url));
  await drawn(page, '#fig9', { timeout: 30000 });
});
after(async () => {
  assert.deepEqual(problems, []);
  await browser?.close();
  server?.stop();
});

async function preset(name) {
  await page.evaluate(() => { document.querySelector('#paper-status').textContent = ''; });
  await page.click(`[data-preset="${name}"]`);
  await page.waitForFunction(() => /computed|drawn|failed/.test(document.querySelector('#paper-status').textContent), null, { timeout: 60000 });
  const status = await page.textContent('#paper-status');
  assert.doesNotMatch(status, /failed/, status);
}

/** Rows of a result table: [label, ...{text, value}]. */
function rows(name) {
  return page.$$eval(`table[data-result="${name}"] tbody tr`, (trs) => trs.map((tr) => [...tr.children].map((c) => ({ text: c.textContent, value: c.dataset.value === undefined ? null : Number(c.dataset.value) }))));
}

// The standard error after "±" (a basis mark such as "(m)" may follow it).
const se = (text) => parseFloat(text.split('±')[1]);

test('Table 1: the virtual gyro RF matches eq. 27 within 3 standard errors', async () => {
  await preset('table1');
  const r = await rows('table1');
  for (const rho of [0, 0.2, -0.13, -0.142]) {
    const kalman = r.find((row) => row[0].text === `ρ = ${rho}: ours, Kalman virtual gyro (steady gain)`);
    const theory = r.find((row) => row[0].text === `ρ = ${rho}: theory, virtual gyro (eq. 27)`);
    assert.ok(kalman && theory, `rows for ρ = ${rho}`);
    const rf = kalman[5].value;
    const expected = Math.sqrt(8 / (1 + 7 * rho));
    assert.ok(Math.abs(theory[5].value - expected) < 1e-9);
    assert.ok(Math.abs(rf - expected) <= 3 * se(kalman[5].text), `ρ = ${rho}: RF ${rf} vs ${expected}`);
    const paper = r.find((row) => row[0].text === `ρ = ${rho}: paper (KF virtual gyro)`);
    assert.ok(paper[5].value > 2, 'the paper\'s RF is shown');
  }
});

test('Table 5: the model predicts RF ≈ 2.16 for the drift, whatever the paper measured', async () => {
  await preset('table5');
  const r = await rows('table5');
  const rrw = r.find((row) => row[0].text.startsWith('RRW'));
  const arw = r.find((row) => row[0].text.startsWith('ARW'));
  assert.ok(Math.abs(rrw[11].value - 2.16) < 0.01, `theory RF ${rrw[11].value}`);
  // The optimal combination's RRW RF lands within 3 standard errors of the theory's.
  assert.ok(Math.abs(rrw[7].value - rrw[11].value) <= 3 * se(rrw[7].text), rrw[7].text);
  assert.equal(arw[3].value, 4.76);
  assert.ok(Math.abs(arw[4].value - 1.57) <= 3 * se(arw[4].text), arw[4].text);
  // The caption asks the question and leaves the verdict to exercise 6 (section 8).
  const caption = await page.textContent('table[data-result="table5"] caption');
  assert.match(caption, /Exercise 6/);
  assert.doesNotMatch(caption, /does not|not reproduce|cannot/i);
});

test('Tables 2–4: the Allan-covariance estimates land near the Table 2 truth', async () => {
  await preset('tables2-4');
  const r = await rows('tables2-4');
  assert.equal(r.length, 6);
  for (const row of r) {
    const truth = row[1].value;
    for (const k of [6, 7, 8]) assert.ok(Math.abs(row[k].value - truth) < 0.15, `${row[0].text}: ${row[k].value} vs ${truth}`);
  }
});

/** Whether the element `selector` lies within the window, at least half of it. */
const inView = (selector) => page.$eval(selector, (el) => {
  const r = el.getBoundingClientRect();
  return Math.min(r.bottom, innerHeight) - Math.max(r.top, 0) >= r.height / 2;
});

test('Figures 2, 4 and 11 are drawn and Figure 11 lands near 40 Hz', async () => {
  await preset('fig2');
  assert.ok(await inkedPixels(page, '#fig2') > 3000);
  // Drawn in section 3, far above the button: scrolled to and named in the status.
  assert.ok(await inView('#fig2'), 'Figure 2 is scrolled into view');
  assert.match(await page.textContent('#paper-status'), /drawn in section “3\. Fusion filter/);
  await page.evaluate(() => document.querySelector('[data-preset="fig11"]').scrollIntoView());
  await preset('fig11');
  assert.ok(await inView('#fig11'), 'Figure 11 is scrolled into view');
  const r = await rows('fig11');
  const ours = r.find((row) => row[0].text.startsWith('ours'))[1].value;
  assert.ok(ours > 36 && ours < 44, `bandwidth ${ours}`);
  await preset('fig4');
  assert.ok(await inkedPixels(page, '#fig4') > 3000);
  await screenshot(page, 'presets');
});
