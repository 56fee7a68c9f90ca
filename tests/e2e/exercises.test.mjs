// Section 8's exercises check themselves: for each one a wrong answer gets "not yet" and a
// hint in its live region, and the core's answer for the current settings (asked of the
// module directly, not read from the page) gets "right"; the worked answer waits in a closed
// <details>. A teacher's link reopens an exercise with its settings, and "new seed" draws a
// seed of one's own, shows it and puts it in the URL.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { pageForFile, shots } from './harness.mjs';

const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

let page, browser;
pageForFile({ chart: '#fig9', ready: (s) => ({ page, browser } = s) });

/** The core's answer to exercise `name` for section 1's current form, from the module. */
function coreAnswer(p, name, extra = {}) {
  return p.evaluate(async ({ name, extra }) => {
    const m = await import('./pkg/gyroarray_web.js');
    const { readConfig } = await import('./js/state.js');
    const config = JSON.stringify(readConfig(document.getElementById('sim-form')));
    if (name === 'estimator-spread') return JSON.parse(m.exerciseSpreadAnswer(config, extra.runs)).answer;
    if (name === 'real-log') {
      const bytes = new Uint8Array(await (await fetch('data/px4-sensor-combined-gyro.csv')).arrayBuffer());
      const logs = await import('./pkg/gyroarray_web_logs.js');
      await logs.default();
      return JSON.parse(logs.exerciseLogAnswer(bytes, 'px4-sensor-combined-gyro.csv', JSON.parse(m.limits()).sqrt_q_omega_deg_h_rt_s));
    }
    return JSON.parse(m.exerciseAnswer(name, config));
  }, { name, extra });
}

const ex = (name) => `[data-exercise="${name}"]`;

/** Types (or picks) `value` for each part of exercise `name`, presses Check, returns the verdict. */
async function answer(name, values) {
  await page.locator(ex(name)).scrollIntoViewIfNeeded(); // an exercise answers once near the screen
  for (const [key, value] of Object.entries(values)) {
    const sel = `${ex(name)} [data-part="${key}"]`;
    const type = await page.getAttribute(sel, 'type');
    if (type === 'radio') await page.check(`${sel}[value="${value}"]`);
    else await page.fill(sel, value);
  }
  await page.evaluate((n) => { document.querySelector(`[data-exercise="${n}"] [aria-live]`).textContent = ''; }, name);
  await page.click(`${ex(name)} .ex-check`);
  await page.waitForFunction((n) => /Right|Not yet/.test(document.querySelector(`[data-exercise="${n}"] [aria-live]`).textContent), name);
  return page.textContent(`${ex(name)} [aria-live]`);
}

/** A wrong response for each part (far off, or the other option) and the right one. */
function responses(a) {
  const wrong = {};
  const right = {};
  for (const p of a.parts) {
    if (p.expected.kind === 'choice') {
      right[p.key] = p.expected.correct;
      wrong[p.key] = p.input.options.find((o) => o.name !== p.expected.correct).name;
    } else {
      right[p.key] = String(Number(p.expected.value.toPrecision(6)));
      wrong[p.key] = String(p.expected.value * 3 + 7);
    }
  }
  return { wrong, right };
}

async function checkExercise(name, extra) {
  const a = await coreAnswer(page, name, extra);
  assert.equal(a.exercise, name);
  const { wrong, right } = responses(a);
  const no = await answer(name, wrong);
  assert.match(no, /^Not yet/, `${name}: a wrong answer is not right`);
  assert.match(no, /Hint: /, `${name}: a wrong answer gets a hint`);
  const yes = await answer(name, right);
  assert.match(yes, /^Right/, `${name}: the core's answer ${JSON.stringify(right)} is right (${yes})`);
  // The worked answer: in a <details>, closed, one item per step of the core's answer.
  const worked = await page.$eval(`${ex(name)} details`, (d) => ({ open: d.open, steps: [...d.querySelectorAll('li')].map((l) => l.textContent) }));
  assert.equal(worked.open, false, `${name}: the worked answer starts closed`);
  assert.deepEqual(worked.steps, a.steps);
  // The exercise says what it is for and how long it takes.
  assert.match(await page.textContent(`${ex(name)} .ex-goal`), /^Goal: .{20,}/);
  assert.match(await page.textContent(`${ex(name)} .ex-time`), /^About \d+ min$/);
  return a;
}

test('the section has at least five exercises, each with a goal, a time, a Check button and a live verdict', async () => {
  const names = await page.$$eval('[data-exercise]', (els) => els.map((e) => e.dataset.exercise));
  assert.ok(names.length >= 5, names.join());
  for (const n of ['pd-limit', 'rf-sqrt-n', 'estimator-spread', 'bandwidth-arw', 'real-log', 'table5-claim']) assert.ok(names.includes(n), n);
  for (const n of names) {
    assert.equal(await page.$$eval(`${ex(n)} button.ex-check`, (b) => b.length), 1);
    assert.equal(await page.$$eval(`${ex(n)} [aria-live]`, (b) => b.length), 1);
    assert.equal(await page.$$eval(`${ex(n)} details summary`, (b) => b.length), 1);
  }
});

test('each theory exercise: a wrong answer gets a hint, the core\'s answer is right', async () => {
  const pd = await checkExercise('pd-limit');
  // Section 1's defaults: N = 8, ρ = −0.13, so the limit is −1/7 and at most 8 gyros share ρ.
  assert.equal(pd.parts[0].expected.value, -1 / 7);
  assert.equal(pd.parts[1].expected.value, 8);
  const rf = await checkExercise('rf-sqrt-n');
  assert.ok(Math.abs(rf.parts[0].expected.value - Math.sqrt(8)) < 1e-12);
  assert.ok(Math.abs(rf.parts[1].expected.value - Math.sqrt(8 / (1 - 7 * 0.13))) < 1e-9);
  await checkExercise('bandwidth-arw');
  await checkExercise('table5-claim');
  await shots(page, '[data-exercise="pd-limit"]', 'exercises-pd-limit');
});

test('the answers follow section 1: a new N changes the limit', async () => {
  await page.fill('#f-gyros', '4');
  await page.locator(ex('pd-limit')).scrollIntoViewIfNeeded();
  await page.waitForFunction(() => /N = 4 /.test(document.querySelector('[data-exercise="pd-limit"] .ex-question').textContent));
  const v = await answer('pd-limit', { rho: '-1/3', n_max: '8' });
  assert.match(v, /^Right/);
  await page.fill('#f-gyros', '8');
  await page.locator(ex('pd-limit')).scrollIntoViewIfNeeded();
  await page.waitForFunction(() => /N = 8 /.test(document.querySelector('[data-exercise="pd-limit"] .ex-question').textContent));
});

test('the estimator-spread exercise runs its Monte Carlo once, fills section 7\'s table and checks against it', async () => {
  await page.fill('#mc-runs', '3');
  // Its questions show before the run: the task and a field for each part.
  assert.match(await page.textContent(`${ex('estimator-spread')} .ex-question`), /Monte Carlo.*ρ12/);
  assert.deepEqual(await page.$$eval(`${ex('estimator-spread')} [data-part]`, (els) => [...new Set(els.map((e) => e.dataset.part))]), ['better', 'rms']);
  await page.click(`${ex('estimator-spread')} .ex-run-mc`);
  await page.waitForFunction(() => document.querySelector('[data-exercise="estimator-spread"]').dataset.ready === 'true', null, { timeout: 180000 });
  assert.ok(await page.$$eval('table[data-result="monte-carlo"] tbody tr', (r) => r.length) >= 1, 'section 7 shows the runs');
  await checkExercise('estimator-spread', { runs: 3 });
});

test('the real-log exercise loads the sample into section 2 with one click and checks its ARW', async () => {
  assert.match(await page.textContent(`${ex('real-log')} .ex-fields`), /ARW of the log's first gyro channel/);
  assert.deepEqual(await page.$$eval(`${ex('real-log')} [data-part]`, (els) => [...new Set(els.map((e) => e.dataset.part))]), ['arw', 'rrw_resolved']);
  await page.click(`${ex('real-log')} .ex-sample`);
  await page.waitForFunction(() => /Read 3 channels/.test(document.querySelector('#data-status').textContent), null, { timeout: 60000 });
  await page.waitForFunction(() => document.querySelector('[data-exercise="real-log"]').dataset.ready === 'true', null, { timeout: 60000 });
  assert.match(await page.textContent('#source'), /px4-sensor-combined-gyro\.csv/);
  const a = await checkExercise('real-log');
  assert.equal(a.parts.find((p) => p.key === 'rrw_resolved').expected.correct, 'no');
  await shots(page, '[data-exercise="real-log"]', 'exercises-real-log');
});

test('Table 5\'s caption does not give exercise 6\'s answer away', async () => {
  await page.click('[data-preset="table5"]');
  await page.waitForFunction(() => /computed|failed/.test(document.querySelector('#paper-status').textContent), null, { timeout: 180000 });
  const caption = await page.textContent('table[data-result="table5"] caption');
  assert.match(caption, /Exercise 6/);
  const a = await coreAnswer(page, 'table5-claim');
  const rho = a.parts.find((p) => p.key === 'rho').expected.value;
  assert.doesNotMatch(caption, new RegExp(`${rho.toFixed(3).replace('.', '\\.').replace('-', '[-−]')}|constant ρ =`));
});

test('the new section has no serious or critical axe violation, with verdicts shown', async () => {
  await page.click(`${ex('pd-limit')} .ex-teacher`);
  await page.evaluate(AXE);
  const found = await page.evaluate(async () => {
    const r = await window.axe.run(document.getElementById('paper'), { resultTypes: ['violations'] });
    return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .flatMap((v) => v.nodes.map((n) => `${v.id} (${v.impact}): ${n.target.join(' ')}`));
  });
  assert.deepEqual(found, []);
  await shots(page, '#exercises', 'exercises');
});

test('a teacher\'s link opens the exercise with its settings', async () => {
  await page.fill('#f-gyros', '5');
  await page.fill('#f-rrw-rho', '-0.2');
  await page.fill('#f-seed', '424242');
  await page.click(`${ex('rf-sqrt-n')} .ex-teacher`);
  const url = await page.getAttribute(`${ex('rf-sqrt-n')} .ex-link a`, 'href');
  assert.match(url, /#ex=rf-sqrt-n$/);
  const fresh = await browser.context.newPage();
  await fresh.goto(url);
  await fresh.waitForSelector('body[data-ready="true"]');
  assert.equal(await fresh.inputValue('#f-gyros'), '5');
  assert.equal(await fresh.inputValue('#f-rrw-rho'), '-0.2');
  assert.equal(await fresh.inputValue('#f-seed'), '424242');
  assert.equal(await fresh.evaluate(() => document.querySelector('.exercise.current')?.dataset.exercise), 'rf-sqrt-n');
  assert.equal(await fresh.evaluate(() => document.activeElement?.dataset.exercise), 'rf-sqrt-n');
  // The exercise answers for the link's settings: eq. 27 for N = 5, ρ = −0.2.
  const a = await coreAnswer(fresh, 'rf-sqrt-n');
  assert.ok(Math.abs(a.parts[1].expected.value - Math.sqrt(5 / (1 - 4 * 0.2))) < 1e-9);
  assert.match(await fresh.textContent('[data-exercise="rf-sqrt-n"] .ex-question'), /5 gyros/);
  await fresh.waitForFunction(() => /analysed them in/.test(document.querySelector('#sim-status').textContent), null, { timeout: 60000 });
  assert.match(fresh.url(), /#ex=rf-sqrt-n$/, 'the run keeps the exercise in the URL');
  await shots(fresh, '[data-exercise="rf-sqrt-n"]', 'exercises-teacher-link');
  await fresh.close();
});

test('"new seed" draws a seed of one\'s own, shows it and carries it in the URL', async () => {
  const seeds = [];
  for (let i = 0; i < 2; i++) {
    const before = await page.inputValue('#f-seed');
    await page.click('#new-seed');
    await page.waitForFunction((b) => document.getElementById('f-seed').value !== b, before);
    const seed = await page.inputValue('#f-seed');
    assert.match(seed, /^\d+$/);
    assert.ok(Number(seed) < 2 ** 32);
    assert.equal(await page.textContent('#seed-shown'), `Your record’s seed: ${seed}`);
    assert.equal(new URL(page.url()).searchParams.get('seed'), seed);
    await page.waitForFunction(() => /analysed them in/.test(document.querySelector('#sim-status').textContent), null, { timeout: 60000 });
    assert.equal(new URL(page.url()).searchParams.get('seed'), seed, 'the run keeps the seed in the URL');
    seeds.push(seed);
  }
  assert.notEqual(seeds[0], seeds[1]);
  // The same URL gives the same record: a fresh page with it shows the same seed and run.
  const fresh = await browser.context.newPage();
  await fresh.goto(page.url());
  await fresh.waitForSelector('body[data-ready="true"]');
  assert.equal(await fresh.inputValue('#f-seed'), seeds[1]);
  await fresh.close();
});
