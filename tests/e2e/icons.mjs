// Draws the page's icon, www/favicon.svg, as the PNGs the web app manifest lists
// (www/icons/icon-SIZE.png), in Chromium. Run after changing the SVG: node tests/e2e/icons.mjs
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, launch, serve } from './harness.mjs';

const SIZES = [192, 512];

const server = await serve();
const browser = await launch();
try {
  const page = await browser.context.newPage();
  await page.goto(server.url + 'favicon.svg');
  for (const size of SIZES) {
    const png = await page.evaluate(async (size) => {
      const img = new Image(size, size);
      img.src = location.href;
      await img.decode();
      // (an SVG document: the canvas is made in the HTML namespace)
      const canvas = Object.assign(document.createElementNS('http://www.w3.org/1999/xhtml', 'canvas'), { width: size, height: size });
      canvas.getContext('2d').drawImage(img, 0, 0, size, size);
      return canvas.toDataURL('image/png').split(',')[1];
    }, size);
    const file = join(ROOT, 'www', 'icons', `icon-${size}.png`);
    writeFileSync(file, Buffer.from(png, 'base64'));
    console.log(file);
  }
} finally {
  await browser.close();
  server.stop();
}
