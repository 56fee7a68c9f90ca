// The run's config <-> the form. The core validates; this module only carries what the
// user typed into JSON, unchanged, so every message comes from one place and names its key.

import { readInput } from '../pkg/gyroarray_web.js';
import { isPageParam } from './url-state.js';

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

// A typed text as a JSON value: a number when it is one, else the text itself (the core
// then says what it expected for that key).
function scalar(text) {
  const t = text.trim();
  return NUMBER.test(t) ? Number(t) : t;
}

function perGyro(text) {
  const parts = text.trim().split(/[\s,;]+/).filter(Boolean);
  return parts.length > 1 ? parts.map(scalar) : scalar(text);
}

function correlation(text) {
  const t = text.trim();
  if (t.startsWith('[')) {
    try { return JSON.parse(t); } catch { return t; }
  }
  return scalar(t);
}

function setPath(obj, path, value) {
  const keys = path.split('.');
  let o = obj;
  for (const k of keys.slice(0, -1)) o = (o[k] ??= {});
  o[keys.at(-1)] = value;
}

/** The config object for the form's current contents (what the user typed, as JSON). */
export function readConfig(form) {
  const cfg = {};
  const kind = form.querySelector('[data-key="input.kind"]').value;
  for (const el of form.querySelectorAll('[data-key]')) {
    const key = el.dataset.key;
    const text = el.value;
    if (key.startsWith('input.') && key !== 'input.kind') {
      const holder = el.closest('[data-input]');
      if (holder && !holder.dataset.input.split(' ').includes(kind)) continue;
    }
    if (text.trim() === '') continue; // omitted: absent, or the core's default
    const value = el.dataset.kind === 'pergyro' ? perGyro(text)
      : el.dataset.kind === 'corr' ? correlation(text)
      : key === 'input.kind' ? text : scalar(text);
    setPath(cfg, key, value);
  }
  if (!cfg.input) cfg.input = { kind };
  return cfg;
}

function show(value) {
  if (Array.isArray(value)) {
    return Array.isArray(value[0]) ? JSON.stringify(value) : value.join(', ');
  }
  return value === null || value === undefined ? '' : String(value);
}

/** Fills the form from a config object (keys it lacks are left as they are). */
export function writeForm(form, cfg) {
  for (const el of form.querySelectorAll('[data-key]')) {
    const value = el.dataset.key.split('.').reduce((o, k) => (o == null ? undefined : o[k]), cfg);
    if (value !== undefined) el.value = show(value);
  }
  showInputFields(form);
}

/** Shows only the input-profile fields of the chosen kind. */
export function showInputFields(form) {
  const kind = form.querySelector('[data-key="input.kind"]').value;
  for (const el of form.querySelectorAll('[data-input]')) {
    el.hidden = !el.dataset.input.split(' ').includes(kind);
  }
}

/** Clears every field message. */
export function clearErrors(form) {
  for (const el of form.querySelectorAll('[data-err]')) el.textContent = '';
  for (const el of form.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
}

/** Shows `message` beside the field of `key` (the nearest enclosing key, else the form). */
export function showError(form, key, message) {
  let k = key.replace(/\[\d+\]/g, '');
  let slot = null;
  while (!slot) {
    slot = form.querySelector(`[data-err="${CSS.escape(k)}"]`);
    if (slot || k === '') break;
    k = k.includes('.') ? k.slice(0, k.lastIndexOf('.')) : '';
  }
  slot ??= form.querySelector('[data-err=""]');
  slot.textContent = message;
  const input = form.querySelector(`[data-key="${CSS.escape(k)}"]`);
  if (input) {
    input.setAttribute('aria-invalid', 'true');
    input.setAttribute('aria-describedby', input.id + '-err');
    slot.id = input.id + '-err';
  }
}

/** The form as URL query parameters: one per non-empty field, keyed by its config key. */
export function formToParams(form) {
  const params = new URLSearchParams();
  for (const el of form.querySelectorAll('[data-key]')) {
    if (el.value.trim() !== '') params.set(el.dataset.key, el.value);
  }
  return params;
}

/** Fills the form from URL query parameters; returns whether any field was set. */
export function paramsToForm(form, params) {
  let any = false;
  for (const el of form.querySelectorAll('[data-key]')) {
    if (params.has(el.dataset.key)) {
      el.value = params.get(el.dataset.key);
      any = true;
    }
  }
  showInputFields(form);
  return any;
}

/** The URL parameters that name no field of the form nor another section's state (a link made by another version of
 * the page, or edited by hand), added to the form's config as typed: `null` when there are
 * none. The core then names what is wrong with them, so the page can say so instead of
 * running a different model. */
export function strayParamsConfig(form, params) {
  const keys = new Set([...form.querySelectorAll('[data-key]')].map((el) => el.dataset.key));
  const stray = [...params.keys()].filter((k) => !keys.has(k) && !isPageParam(k));
  if (stray.length === 0) return null;
  const cfg = readConfig(form);
  for (const k of stray) setPath(cfg, k, scalar(params.get(k)));
  return cfg;
}

/** The number typed into `input`, read by the core's rule for the input named `kind`: null
 * when empty and allowed; undefined when refused, after the core's message is written into
 * the form's `[data-err=kind]` and the input is marked invalid. */
export function typed(form, kind, input) {
  const slot = form.querySelector(`[data-err="${kind}"]`);
  slot.textContent = '';
  input.removeAttribute('aria-invalid');
  try {
    return readInput(kind, input.value) ?? null;
  } catch (e) {
    slot.textContent = e.message;
    input.setAttribute('aria-invalid', 'true');
    return undefined;
  }
}
