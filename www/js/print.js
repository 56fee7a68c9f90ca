// The handout: printing the page, or one part of it (an exercise, a table). A print button
// names what it prints with data-print (a selector); everything beside that part, up to
// <body>, is left out of the print until it is done. Before any print the charts are drawn
// again at the paper's width (their text keeps its size on paper), after it at their box's.
import { redraw } from './render.js';

/** Chart width on paper, CSS px: A4's 210 mm (and Letter's 216) less 2 × 15 mm margins. */
const PAPER_PX = 680;

let printing = false;
function before() {
  if (printing) return;
  printing = true;
  redraw(PAPER_PX);
}
function after() {
  if (!printing) return;
  printing = false;
  for (const el of document.querySelectorAll('[data-print-hidden]')) delete el.dataset.printHidden;
  redraw();
}
addEventListener('beforeprint', before);
addEventListener('afterprint', after);

/** Prints `part` alone: its siblings and its ancestors' siblings are hidden from the print. */
function printOnly(part) {
  for (let e = part; e.parentElement && e !== document.body; e = e.parentElement) {
    for (const s of e.parentElement.children) if (s !== e) s.dataset.printHidden = '';
  }
  print();
}

/** A button that prints the element `selector` (its table's scrolling region, for a table). */
export function printButton(label, selector) {
  const b = Object.assign(document.createElement('button'), { type: 'button', textContent: label });
  b.dataset.print = selector;
  b.addEventListener('click', () => {
    const el = document.querySelector(selector);
    if (el) printOnly(el.closest('.table-scroll') ?? el);
  });
  return b;
}
