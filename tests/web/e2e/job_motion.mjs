// The job page's pictures of the motion in a real browser (browser.mjs): the snapshot figure
// holds one outline per body, plane and snapshot, and the animation advances by itself, with
// the run's contact episodes on its bar. Screenshots of the page go to OUTDIR.
//   node job_motion.mjs URL OUTDIR OUTLINES CONTACTS
import { openBrowser } from './browser.mjs';

const [url, outdir, expectedOutlines, expectedContacts] = process.argv.slice(2);
const page = await openBrowser(outdir);
await page.navigate(url);
const outlines = await page.evaluate("document.querySelectorAll('svg.settler-motion path.outline').length");
if (outlines !== Number(expectedOutlines))
  page.fail(`the snapshot figure has ${outlines} outlines, expected ${expectedOutlines}`);
// The animation draws once its frames arrive, then a timer moves it on.
let first = -1;
for (let i = 0; i < 50 && first < 0; ++i) {
  await page.sleep(100);
  first = Number(await page.evaluate("document.getElementById('animation').dataset.frame"));
}
if (first < 0) page.fail('the animation never drew a frame');
await page.screenshot('motion.png');
await page.sleep(700);
const later = Number(await page.evaluate("document.getElementById('animation').dataset.frame"));
if (later === first) page.fail(`the animation stayed at frame ${first}`);
const drawnOutlines = await page.evaluate("document.querySelectorAll('#animation path.anim-outline').length");
if (drawnOutlines !== 4) page.fail(`the animation's frame shows ${drawnOutlines} outlines, expected 4`);
const contacts = await page.evaluate("document.querySelectorAll('#animation rect.contact-span').length");
if (contacts !== Number(expectedContacts))
  page.fail(`the animation's bar marks ${contacts} contact episodes, expected ${expectedContacts}`);
// Paused, it stays.
await page.evaluate("document.getElementById('play').click()");
const paused = Number(await page.evaluate("document.getElementById('animation').dataset.frame"));
await page.sleep(500);
const still = Number(await page.evaluate("document.getElementById('animation').dataset.frame"));
if (still !== paused) page.fail(`paused at frame ${paused}, the animation moved to ${still}`);
await page.evaluate("document.getElementById('snapshots').scrollIntoView()");
await page.screenshot('snapshots.png');
console.log(JSON.stringify({ outlines, first, later, drawnOutlines, contacts, paused }));
page.done();
