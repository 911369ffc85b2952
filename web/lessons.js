// The guided lessons and the presets menu. The core holds the lessons
// (bowden_core::lessons): their steps, their links and their text, with
// every number filled from the step's runs in a worker. This module only
// shows them and says which link the page should load.

/**
 * `{id, step}` for a lesson fragment `lesson=<id>&step=<n>` (step 1 when
 * absent), `null` for any other fragment. A bad step number is kept as
 * given, so that the core's refusal can name it.
 */
export function parseLessonFragment(fragment) {
  if (!fragment.startsWith('lesson=')) return null;
  const params = new URLSearchParams(fragment);
  const id = params.get('lesson') ?? '';
  const raw = params.get('step');
  const step = raw === null ? 1 : /^[0-9]{1,4}$/.test(raw) ? Number(raw) : NaN;
  return { id, step };
}

/** The fragment of step `step` of lesson `id`. */
export function lessonFragment(id, step) {
  return `lesson=${encodeURIComponent(id)}&step=${step}`;
}

const $ = (id) => document.getElementById(id);

export class LessonPanel {
  /**
   * `list`: the core's lessons (`lessons()`); `pool`: the compute pool;
   * `stepLink(id, step)`: the step's link, at once (`lessonLink`), or a
   * throw with the core's message; `load(link)`: makes `link` the page's
   * scenario and runs it; `go(fragment)`: puts a fragment in the address
   * and opens what it names, even when the address already says it.
   */
  constructor({ list, pool, stepLink, load, go }) {
    this.list = list;
    this.pool = pool;
    this.stepLink = stepLink;
    this.load = load;
    this.go = go;
    this.active = null;
    this.root = $('lesson-panel');
    const select = $('lesson-select');
    for (const l of list) {
      const o = document.createElement('option');
      o.value = l.id;
      o.textContent = l.title;
      select.append(o);
    }
    select.addEventListener('change', () => {
      if (select.value) this.go(lessonFragment(select.value, 1));
      select.value = '';
    });
    $('lesson-prev').addEventListener('click', () => this.step(-1));
    $('lesson-next').addEventListener('click', () => this.step(1));
    $('lesson-back').addEventListener('click', () => {
      if (this.active) this.go(lessonFragment(this.active.id, this.active.step));
    });
    $('lesson-close').addEventListener('click', () => this.close());
  }

  /**
   * Opens step `step` of lesson `id`: loads its link at once and fills its
   * text when the worker has computed its numbers. Throws with the core's
   * message for an unknown lesson or step, leaving the page as it was.
   */
  open(id, step) {
    const link = this.stepLink(id, step);
    const lesson = this.list.find((l) => l.id === id);
    this.active = { id, step, link, steps: lesson.steps.length };
    this.root.hidden = false;
    this.root.dataset.lesson = id;
    this.root.dataset.step = String(step);
    delete this.root.dataset.ready;
    $('lesson-title').textContent = `Lesson: ${lesson.title}`;
    $('lesson-summary').textContent = lesson.summary;
    const steps = $('lesson-steps');
    steps.replaceChildren(
      ...lesson.steps.map((title, i) => {
        const li = document.createElement('li');
        const b = document.createElement('button');
        b.type = 'button';
        b.className = 'secondary';
        // On a phone only the number shows; the title stays its name.
        const label = document.createElement('span');
        label.className = 'step-title';
        label.textContent = title;
        b.append(label);
        b.setAttribute('aria-label', `Step ${i + 1}: ${title}`);
        if (i + 1 === step) b.setAttribute('aria-current', 'step');
        b.addEventListener('click', () => this.go(lessonFragment(id, i + 1)));
        li.append(b);
        return li;
      }),
    );
    $('lesson-step-title').textContent = `Step ${step} of ${lesson.steps.length}: ${lesson.steps[step - 1]}`;
    $('lesson-change').textContent = '';
    $('lesson-notice').textContent = 'Computing this step’s numbers…';
    $('lesson-question-box').hidden = true;
    $('lesson-edited').hidden = true;
    $('lesson-prev').disabled = step <= 1;
    $('lesson-next').disabled = step >= lesson.steps.length;
    $('lesson-command').textContent = `bowden lesson ${id} --step ${step}`;
    this.load(link);
    const asked = this.active;
    this.pool
      .run('lesson', [{ kind: 'lesson-step', lesson: id, step }])
      .then(([r]) => {
        if (this.active !== asked) return;
        $('lesson-change').textContent = r.change ? `This step changes ${r.change}.` : 'The lesson starts here.';
        $('lesson-notice').textContent = r.notice;
        const last = step === r.steps;
        $('lesson-question-box').hidden = !last;
        $('lesson-question').textContent = r.question;
        this.root.dataset.ready = 'true';
      })
      .catch((err) => {
        if (this.active !== asked || err?.name === 'Cancelled') return;
        $('lesson-notice').textContent = `The numbers could not be computed: ${err?.message ?? err}`;
      });
  }

  step(delta) {
    if (!this.active) return;
    const next = this.active.step + delta;
    if (next >= 1 && next <= this.active.steps) this.go(lessonFragment(this.active.id, next));
  }

  close() {
    this.active = null;
    this.root.hidden = true;
    this.pool.cancel('lesson');
  }

  /**
   * The address for the page's scenario `link`: the lesson fragment while
   * the scenario is the open step's, else `null` (the link itself). An
   * edit away from the step says so, with a way back.
   */
  fragmentFor(link) {
    if (!this.active) return null;
    const onStep = link === this.active.link;
    $('lesson-edited').hidden = onStep;
    $('lesson-back').textContent = `Back to step ${this.active.step}`;
    return onStep ? lessonFragment(this.active.id, this.active.step) : null;
  }
}

/**
 * Fills the presets menu (`<select id="presets">`) with the core's presets
 * (`presets()`), grouped; choosing one calls `open(preset)`.
 */
export function setupPresets(presets, open) {
  const select = $('presets');
  const groups = new Map();
  presets.forEach((p, i) => {
    if (!groups.has(p.group)) {
      const g = document.createElement('optgroup');
      g.label = p.group;
      groups.set(p.group, g);
      select.append(g);
    }
    const o = document.createElement('option');
    o.value = String(i);
    o.textContent = p.label;
    groups.get(p.group).append(o);
  });
  select.addEventListener('change', () => {
    const p = presets[Number(select.value)];
    select.value = '';
    if (p) open(p);
  });
}
