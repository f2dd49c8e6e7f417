// The playbook editor: a textarea with a gutter of line numbers that scrolls with it, and the
// compiler's diagnostics (the `huddle check --format=json` document of docs/language.md) shown
// at their lines: a marker in the gutter and a tint on the line, plus a list of messages in
// which clicking one puts the cursor on its span.
//
// The gutter and the tint layer are plain elements beside the textarea, not inside it: the
// textarea never wraps (wrap="off"), and all three share one font and line height (style.css
// --editor-line), so line n of the text is always row n of the gutter; a scroll of the textarea
// moves the other two by the same amount.

import { el } from './model.js';

const SEVERITY = { error: 3, warning: 2, note: 1, help: 0 };
// Spans in this file are in the compiler's built-in prelude, not in the text being edited.
const PRELUDE = '<prelude>';

export class PlaybookEditor {
  constructor({ textarea, gutter, marks, list, status }) {
    this.textarea = textarea;
    this.gutter = gutter;
    this.marks = marks;
    this.list = list;
    this.status = status;
    this.gutterInner = el('div', { class: 'gutter-inner' });
    gutter.replaceChildren(this.gutterInner);
    this.lineCount = 0;
    this.byLine = new Map(); // line -> {level, messages[]}
    textarea.addEventListener('input', () => this.renderGutter());
    textarea.addEventListener('scroll', () => this.syncScroll());
    this.renderGutter();
  }

  get text() {
    return this.textarea.value;
  }

  setText(text) {
    this.textarea.value = text;
    this.textarea.scrollTop = 0;
    this.textarea.scrollLeft = 0;
    this.setDiagnostics(null);
    this.renderGutter();
  }

  lineHeight() {
    return parseFloat(getComputedStyle(this.textarea).lineHeight) || 18;
  }

  renderGutter() {
    const lines = this.textarea.value.split('\n').length;
    if (lines !== this.lineCount) {
      this.lineCount = lines;
      const rows = [];
      for (let n = 1; n <= lines; n++) rows.push(el('div', { class: 'ln', 'data-line': n, text: n }));
      // Room for the textarea's horizontal scrollbar, so the last line can scroll fully into view.
      rows.push(el('div', { style: 'height: 24px' }));
      this.gutterInner.replaceChildren(...rows);
    }
    this.applyMarkers();
    this.syncScroll();
  }

  syncScroll() {
    this.gutter.scrollTop = this.textarea.scrollTop;
    this.marks.style.transform = `translateY(${-this.textarea.scrollTop}px)`;
  }

  /** Shows a diagnostics document, or clears the diagnostics with null. */
  setDiagnostics(doc) {
    this.byLine = new Map();
    const items = [];
    const diagnostics = doc && Array.isArray(doc.diagnostics) ? doc.diagnostics : [];
    const note = (d, line) => {
      if (!line) return;
      const entry = this.byLine.get(line) || { level: d.level, messages: [] };
      if ((SEVERITY[d.level] ?? 0) > (SEVERITY[entry.level] ?? 0)) entry.level = d.level;
      entry.messages.push(`${d.level}[${d.code}]: ${d.message}`);
      this.byLine.set(line, entry);
    };
    const item = (d, isChild) => {
      const span = primarySpan(d);
      const here = span && span.file !== PRELUDE ? span : null;
      note(d, here && here.line_start);
      const where = here ? `${here.line_start}:${here.column_start}`
        : span ? `${span.file}:${span.line_start}` : 'file';
      const button = el('button', {
        type: 'button',
        title: here ? `go to line ${here.line_start}` : 'not in this file',
        onclick: () => { if (here) this.gotoSpan(here); },
      }, el('span', { class: 'where', text: where }),
      el('span', { class: 'code-tag', text: `${d.level}[${d.code}]` }), d.message);
      return el('li', {
        class: isChild ? 'child' : null,
        'data-level': d.level, 'data-code': d.code, 'data-line': here ? here.line_start : null,
      }, button);
    };
    for (const d of diagnostics) {
      items.push(item(d, false));
      for (const c of d.children || []) items.push(item(c, true));
    }
    this.list.replaceChildren(...items);
    this.applyMarkers();
  }

  applyMarkers() {
    for (const row of this.gutterInner.querySelectorAll('.ln')) {
      const entry = this.byLine.get(Number(row.dataset.line));
      if (entry) {
        row.dataset.level = entry.level;
        row.title = entry.messages.join('\n');
      } else {
        delete row.dataset.level;
        row.removeAttribute('title');
      }
    }
    const lh = this.lineHeight();
    const tints = [...this.byLine.entries()].map(([line, entry]) => el('div', {
      class: 'mark', 'data-level': entry.level, style: `top: ${4 + (line - 1) * lh}px`,
    }));
    this.marks.replaceChildren(...tints);
  }

  /** Puts the cursor on a span (selecting it) and scrolls its line into view. */
  gotoSpan(span) {
    const lines = this.textarea.value.split('\n');
    const line = Math.min(Math.max(1, span.line_start), lines.length);
    let start = 0;
    for (let i = 0; i < line - 1; i++) start += lines[i].length + 1;
    const len = lines[line - 1].length;
    const from = start + Math.min(len, Math.max(0, span.column_start - 1));
    // A span that runs onto later lines is selected to the end of its first line.
    const endCol = span.line_end === span.line_start ? span.column_end - 1 : len;
    const to = start + Math.min(len, Math.max(from - start, endCol));
    this.textarea.focus();
    this.textarea.setSelectionRange(from, to);
    const lh = this.lineHeight();
    this.textarea.scrollTop = Math.max(0, (line - 1) * lh - this.textarea.clientHeight / 3);
    this.syncScroll();
  }

  /** The 1-based line the cursor is on. */
  cursorLine() {
    return this.textarea.value.slice(0, this.textarea.selectionStart).split('\n').length;
  }
}

function primarySpan(d) {
  const spans = Array.isArray(d.spans) ? d.spans : [];
  return spans.find((s) => s.is_primary) || spans[0] || null;
}
