// End-to-end check of the pages in a real browser (browser.mjs): the diagram page draws every
// point, a real mouse click on one opens its job page, and that page shows its plots.
// Screenshots of both pages go to OUTDIR.
//   node diagram_click.mjs URL OUTDIR POINTS
import { openBrowser } from './browser.mjs';

const [url, outdir, expectedPoints] = process.argv.slice(2);
const page = await openBrowser(outdir);
await page.navigate(url);
const drawn = await page.evaluate("document.querySelectorAll('svg.settler-diagram a.point').length");
if (drawn !== 2 * Number(expectedPoints))
  page.fail(`the diagram drew ${drawn} markers, expected ${2 * expectedPoints} (every point in both panels)`);
await page.screenshot('diagram.png');

// A real click over the first labelled point of panel (a).
const box = await page.evaluate(`(() => {
  const a = document.querySelector('svg.settler-diagram a.point[data-panel="0"]');
  const r = a.getBoundingClientRect();
  return { x: r.left + r.width / 2, y: r.top + r.height / 2, job: a.dataset.job };
})()`);
await page.clickAndLoad(box.x, box.y);
const where = await page.evaluate('location.pathname');
if (where !== `/jobs/${box.job}`) page.fail(`the click led to ${where}, expected /jobs/${box.job}`);
const plots = await page.evaluate("document.querySelectorAll('svg.settler-plot').length");
const lines = await page.evaluate("document.querySelectorAll('svg.settler-plot path.series').length");
if (plots < 5 || lines < 5) page.fail(`the job page shows ${plots} plots with ${lines} lines`);
await page.screenshot('job.png');
console.log(JSON.stringify({ markers: drawn, clicked_job: Number(box.job), page: where, plots, lines }));
page.done();
