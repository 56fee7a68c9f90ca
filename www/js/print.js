// The handout: printing the page, or one part of it (an exercise, a table). A print button
// names what it prints with data-print (a selector); everything beside that part, up to
// <body>, is left out of the print until it is done. (The charts redraw themselves at the
// paper's width for a print: render.js.)

addEventListener('afterprint', () => {
  for (const el of document.querySelectorAll('[data-print-hidden]')) delete el.dataset.printHidden;
});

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
