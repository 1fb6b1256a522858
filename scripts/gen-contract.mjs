// Reads the C ABI (wasm/include/mocon.h) and writes what the other side of
// it needs, so that the header is the one place the contract is written:
//   node scripts/gen-contract.mjs ts [--dir DIR] [--check]
//       web/src/engine/mc.ts (the enum constants, one export each, so that a
//       bundle keeps only those it uses) and web/src/engine/contract.ts (the
//       exported functions' types, the contract's hash); --check writes
//       nothing and fails naming a file that is not what the header makes
//   node scripts/gen-contract.mjs exports    the wasm module's export list, comma-separated
//   node scripts/gen-contract.mjs c OUT      the C++ source of mc_contract() and
//       mc_contract_hash(): the same constants as the compiler evaluates them
// --header PATH reads another header (the tests feed it broken ones).
// scripts/build-core.sh runs `ts`; wasm/CMakeLists.txt runs `exports` and `c`
// at configure time. Plain Node, no dependencies: CMake runs it before npm
// packages matter. Files are rewritten only when their text changes, so an
// unchanged header triggers no rebuild.
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const DEFAULT_HEADER = resolve(root, 'wasm/include/mocon.h');
const DEFAULT_TS_DIR = resolve(root, 'web/src/engine');

class ContractError extends Error {}

// Comments become spaces (newlines kept) so that line numbers still hold.
function stripComments(text) {
  return text.replace(/\/\/[^\n]*|\/\*[\s\S]*?\*\//g, (c) => c.replace(/[^\n]/g, ' '));
}

// Drops preprocessor lines and the C++-only blocks (the extern "C" wrapper).
function stripPreprocessor(text, where) {
  const lines = text.split('\n');
  let cplusplus = 0;
  return lines
    .map((line, i) => {
      const t = line.trim();
      if (/^#\s*ifdef\s+__cplusplus\b/.test(t)) {
        cplusplus++;
        return '';
      }
      if (cplusplus > 0) {
        if (/^#\s*endif\b/.test(t)) cplusplus--;
        return '';
      }
      if (/^#\s*define\s+MC_/.test(t)) throw new ContractError(`${where(i)}: a constant as #define; write it as an enum so that both sides read it`);
      return t.startsWith('#') ? '' : line;
    })
    .join('\n');
}

// Integer constant expressions of enum values: literals, earlier names, + - * / ( ).
function evaluate(text, known, at) {
  const expr = text.trim();
  const tokens = expr.match(/\s*(\d+|[A-Za-z_]\w*|[-+*/()])/gy);
  if (!tokens || tokens.join('').length !== expr.length) throw new ContractError(`${at}: cannot read the value '${expr.trim()}' (integers, earlier names, + - * / and parentheses)`);
  const ts = tokens.map((t) => t.trim());
  let p = 0;
  const factor = () => {
    const t = ts[p++];
    if (t === undefined) throw new ContractError(`${at}: the value '${expr.trim()}' ends early`);
    if (t === '-') return -factor();
    if (t === '(') {
      const v = sum();
      if (ts[p++] !== ')') throw new ContractError(`${at}: unbalanced parentheses in '${expr.trim()}'`);
      return v;
    }
    if (/^\d+$/.test(t)) return Number(t);
    if (/^[A-Za-z_]/.test(t)) {
      if (!known.has(t)) throw new ContractError(`${at}: '${t}' is not a constant defined above`);
      return known.get(t);
    }
    throw new ContractError(`${at}: unexpected '${t}' in '${expr.trim()}'`);
  };
  const product = () => {
    let v = factor();
    while (ts[p] === '*' || ts[p] === '/') v = ts[p++] === '*' ? v * factor() : Math.trunc(v / factor());
    return v;
  };
  const sum = () => {
    let v = product();
    while (ts[p] === '+' || ts[p] === '-') v = ts[p++] === '+' ? v + product() : v - product();
    return v;
  };
  const v = sum();
  if (p !== ts.length) throw new ContractError(`${at}: unexpected '${ts[p]}' in '${expr.trim()}'`);
  return v;
}

// Types a wasm32 function takes and returns as a JS number; pointers always are.
const SCALARS = new Set(['void', 'char', 'int', 'unsigned', 'unsigned int', 'float', 'double']);

function readType(text, structs, at) {
  const pointer = text.includes('*');
  const base = text.replace(/\*/g, ' ').replace(/\bconst\b/g, ' ').replace(/\s+/g, ' ').trim();
  if (!SCALARS.has(base) && !structs.has(base)) {
    throw new ContractError(`${at}: type '${text.trim()}' is not one the wasm side passes as a number (${[...SCALARS].join(', ')}, an mc_ struct, or a pointer)`);
  }
  return { pointer, base };
}

const camel = (s) => s.replace(/_([a-z0-9])/g, (_, c) => c.toUpperCase());

/**
 * The contract in a header's text: enum constants { name, value, line } in
 * header order, functions { name, returns: 'void' | 'number', params, line }.
 */
function parseHeader(text, file = 'mocon.h') {
  const lineOf = (offset) => text.slice(0, offset).split('\n').length;
  const body = stripPreprocessor(stripComments(text), (i) => `${file}:${i + 1}`);
  const constants = [];
  const known = new Map();
  const functions = [];
  const structs = new Set();
  // sticky: a statement this cannot read stops the scan, and the rest is reported
  const stmt = /([^;{}]*(?:\{[^}]*\})?[^;{}]*);/y;
  let m;
  let end = 0;
  while ((m = stmt.exec(body))) {
    end = stmt.lastIndex;
    const s = m[1];
    if (!s.trim()) continue;
    const at = `${file}:${lineOf(m.index + s.search(/\S/))}`;
    const e = /^\s*enum\s*(\w+\s*)?\{([^}]*)\}\s*$/.exec(s);
    if (e) {
      let next = 0;
      const entriesAt = m.index + s.indexOf('{') + 1;
      let offset = entriesAt;
      for (const raw of e[2].split(',')) {
        const entryAt = `${file}:${lineOf(offset + Math.max(0, raw.search(/\S/)))}`;
        offset += raw.length + 1;
        if (!raw.trim()) continue;
        const [, name, expr] = /^\s*([A-Za-z_]\w*)\s*(?:=([\s\S]*))?$/.exec(raw) ?? [];
        if (!name) throw new ContractError(`${entryAt}: cannot read the enum entry '${raw.trim()}'`);
        if (!name.startsWith('MC_')) throw new ContractError(`${entryAt}: enum constant '${name}' does not start with MC_`);
        if (known.has(name)) throw new ContractError(`${entryAt}: '${name}' is defined twice`);
        const value = expr === undefined ? next : evaluate(expr, known, entryAt);
        constants.push({ name, value, line: Number(entryAt.slice(file.length + 1)) });
        known.set(name, value);
        next = value + 1;
      }
      continue;
    }
    const t = /^\s*typedef\s+struct\s+(\w+)\s+(\w+)\s*$/.exec(s);
    if (t) {
      structs.add(t[2]);
      continue;
    }
    const f = /^\s*([\w\s*]+?)\s*\b(mc_\w+)\s*\(([^)]*)\)\s*$/.exec(s);
    if (!f) throw new ContractError(`${at}: cannot read this declaration (an enum, a typedef struct, or an mc_ function): '${s.trim().replace(/\s+/g, ' ')}'`);
    const [, ret, name, plist] = f;
    const where = `${at}: ${name}`;
    const r = readType(ret, structs, where);
    const params =
      plist.trim() === 'void'
        ? []
        : plist.split(',').map((p) => {
            const pm = /^([\s\S]*?[\s*])([A-Za-z_]\w*)\s*$/.exec(p.trim());
            if (!pm) throw new ContractError(`${where}: cannot read the parameter '${p.trim()}' (a type and a name)`);
            readType(pm[1], structs, `${where}, parameter ${pm[2]}`);
            return pm[2];
          });
    if (functions.some((g) => g.name === name)) throw new ContractError(`${where} is declared twice`);
    functions.push({ name, returns: r.base === 'void' && !r.pointer ? 'void' : 'number', params, line: Number(at.slice(file.length + 1)) });
  }
  const rest = body.slice(end).trim();
  if (rest) throw new ContractError(`${file}:${lineOf(body.length - body.slice(end).trimStart().length)}: cannot read the text from here on (a declaration without ';', or a definition)`);
  if (functions.length === 0) throw new ContractError(`${file}: declares no mc_ function`);
  return { constants, functions };
}

/** The names the wasm module exports for the header's functions. */
const exportNames = (contract) => contract.functions.map((f) => `_${f.name}`);

/** mc_contract()'s text: the constants as JSON, in header order. */
const contractJson = (contract) => `{${contract.constants.map((c) => `"${c.name}":${c.value}`).join(',')}}`;

/** FNV-1a, 32 bits, of an ASCII text; the C side (renderC) computes the same. */
function fnv1a(text) {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) h = Math.imul(h ^ text.charCodeAt(i), 0x01000193) >>> 0;
  return h;
}

/** The TypeScript files, by name: mc.ts and contract.ts. */
function renderTs(contract, headerPath) {
  const from = `// Generated from ${relative(root, headerPath)} by scripts/gen-contract.mjs (scripts/build-core.sh runs it); do not edit.`;
  const checked = '// tests/unit/contract.test.ts fails when it and the header or the built core disagree.';
  for (const c of contract.constants) {
    if (!/^[A-Za-z_]\w*$/.test(c.name.slice(3))) throw new ContractError(`line ${c.line}: ${c.name} without its MC_ prefix is not a TypeScript name`);
  }
  const mc = [
    from,
    checked,
    '// The enum constants of mocon.h, named without their MC_ prefix: import * as MC.',
    '',
    ...contract.constants.map((c) => `export const ${c.name.slice(3)} = ${c.value};`),
    '',
  ];
  const ts = [
    from,
    checked,
    '',
    '/** The functions of mocon.h as the wasm module exports them: pointers and numbers are numbers. */',
    'export interface CoreExports {',
    ...contract.functions.map((f) => `  _${f.name}(${f.params.map((p) => `${camel(p)}: number`).join(', ')}): ${f.returns};`),
    '}',
    '',
    "/** FNV-1a of mc_contract()'s text for these constants: what mc_contract_hash() of a core built from the same header returns. */",
    `export const CONTRACT_HASH = 0x${fnv1a(contractJson(contract)).toString(16).padStart(8, '0')};`,
    '',
  ];
  return { 'mc.ts': mc.join('\n'), 'contract.ts': ts.join('\n') };
}

function renderC(contract, headerPath) {
  return [
    `// Generated from ${relative(root, headerPath)} by scripts/gen-contract.mjs at configure time; do not edit.`,
    '// mc_contract(): the header\'s enum constants as this compiler evaluates them.',
    '#include <cstdint>',
    '#include <string>',
    '',
    '#include "mocon.h"',
    '',
    'namespace {',
    'struct Constant {',
    '  const char* name;',
    '  long long value;',
    '};',
    'const Constant kConstants[] = {',
    ...contract.constants.map((c) => `    {"${c.name}", ${c.name}},`),
    '};',
    '}  // namespace',
    '',
    'const char* mc_contract(void) {',
    '  static const std::string json = [] {',
    '    std::string s = "{";',
    '    for (const Constant& c : kConstants) {',
    '      if (s.size() > 1) s += ",";',
    '      s += std::string("\\"") + c.name + "\\":" + std::to_string(c.value);',
    '    }',
    '    return s + "}";',
    '  }();',
    '  return json.c_str();',
    '}',
    '',
    '// FNV-1a, 32 bits, as scripts/gen-contract.mjs computes it for contract.ts',
    'int mc_contract_hash(void) {',
    '  uint32_t h = 2166136261u;',
    '  for (const char* s = mc_contract(); *s; s++) h = (h ^ (unsigned char)*s) * 16777619u;',
    '  return (int)h;',
    '}',
    '',
  ].join('\n');
}

function writeIfChanged(path, text) {
  if (existsSync(path) && readFileSync(path, 'utf8') === text) return;
  writeFileSync(path, text);
}

function main(argv) {
  const args = argv.slice(2);
  const opt = (name) => {
    const i = args.indexOf(name);
    if (i < 0) return undefined;
    const v = args[i + 1];
    if (v === undefined || v.startsWith('--')) throw new ContractError(`${name} needs a value`);
    args.splice(i, 2);
    return v;
  };
  const headerPath = resolve(opt('--header') ?? DEFAULT_HEADER);
  const dir = resolve(opt('--dir') ?? DEFAULT_TS_DIR);
  const check = args.includes('--check');
  const [what, out, ...extra] = args.filter((a) => a !== '--check');
  if (extra.length) throw new ContractError(`unexpected arguments: ${extra.join(' ')}`);
  if (!existsSync(headerPath)) throw new ContractError(`${headerPath}: no such header`);
  const contract = parseHeader(readFileSync(headerPath, 'utf8'), relative(process.cwd(), headerPath) || headerPath);
  if (what === 'ts') {
    if (out) throw new ContractError(`ts: unexpected argument ${out} (--dir DIR)`);
    for (const [name, text] of Object.entries(renderTs(contract, headerPath))) {
      const path = resolve(dir, name);
      if (!check) writeIfChanged(path, text);
      else if (!existsSync(path) || readFileSync(path, 'utf8') !== text) {
        throw new ContractError(`${relative(process.cwd(), path)} is not what ${relative(process.cwd(), headerPath)} makes: run scripts/build-core.sh (or node scripts/gen-contract.mjs ts) and commit it`);
      }
    }
  } else if (what === 'exports') {
    process.stdout.write(exportNames(contract).join(','));
  } else if (what === 'c') {
    if (!out) throw new ContractError('c: give the output file');
    writeIfChanged(resolve(out), renderC(contract, headerPath));
  } else {
    throw new ContractError(`usage: gen-contract.mjs ts [--dir DIR] [--check] | exports | c OUT  [--header PATH]`);
  }
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  try {
    main(process.argv);
  } catch (e) {
    if (!(e instanceof ContractError)) throw e;
    process.stderr.write(`gen-contract: ${e.message}\n`);
    process.exit(1);
  }
}
