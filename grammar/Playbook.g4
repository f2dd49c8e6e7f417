// The playbook language (docs/language.md). ANTLR 4 grammar; the C++ parser is generated from
// this file into the build tree at build time and is only ever included by compiler/syntax/.
//
// Line breaks and indentation carry no meaning: every declaration and every directive starts
// with an upper-case keyword, which is what delimits the free-standing name lists of ROLES and
// ORDER and the expressions of PREDICATE and UTILITY.
grammar Playbook;

// ---------------------------------------------------------------------------------------------
// Declarations

playbook : declaration* EOF ;

declaration
    : playDecl
    | teamDecl
    | defaultDecl
    | commTimeoutDecl
    | leaderDecl
    | forbidDecl
    | fixedDecl
    | coordinationDecl
    | selectionDecl
    | adaptDecl
    | outcomeDecl
    | predicateDecl
    | roleDecl
    ;

playDecl : PLAY NAME playDirective* ;

playDirective
    : APPLICABLE literal+          # applicableDirective
    | ROLES NUMBER NAME*           # rolesDirective
    | ORDER NAME+                  # orderDirective
    | WEIGHT signedNumber          # weightDirective
    | DURATION NUMBER              # durationDirective
    ;

literal : BANG? NAME ;

teamDecl         : TEAM NUMBER ;
defaultDecl      : DEFAULT NAME ;
commTimeoutDecl  : COMM_TIMEOUT NUMBER ;
leaderDecl       : LEADER (NAME | NUMBER) ;
forbidDecl       : FORBID NAME ARROW NAME ;
fixedDecl        : FIXED NUMBER NAME ;
coordinationDecl : COORDINATION NAME (HYSTERESIS NUMBER)? ;
selectionDecl    : SELECTION NAME ;
adaptDecl        : ADAPT NAME adaptOption* ;
outcomeDecl      : OUTCOME NAME signedNumber ;

adaptOption
    : RATE NUMBER                  # rateOption
    | BOUNDS NUMBER NUMBER         # boundsOption
    ;

predicateDecl : PREDICATE NAME ASSIGN expr predicateOption* ;
predicateOption
    : HYSTERESIS NUMBER            # hysteresisOption
    | HOLD NUMBER                  # holdOption
    ;

roleDecl : ROLE NAME roleClause* ;
roleClause
    : BEHAVIOR NAME                                                  # behaviorClause
    | REGION signedNumber signedNumber signedNumber signedNumber     # regionClause
    | UTILITY expr                                                   # utilityClause
    ;

signedNumber : MINUS? NUMBER ;

// ---------------------------------------------------------------------------------------------
// Expressions, loosest binding first. Written as loops rather than left recursion so that a long
// chain `a + b + c + ...` never recurses in the generated parser.

expr           : andExpr (OR andExpr)* ;
andExpr        : notExpr (AND notExpr)* ;
notExpr        : NOT notExpr | comparison ;
comparison     : additive (compareOp additive)? ;
compareOp      : LT | LE | GT | GE | EQ | NE ;
additive       : multiplicative (addOp multiplicative)* ;
addOp          : PLUS | MINUS ;
multiplicative : unary (mulOp unary)* ;
mulOp          : STAR | SLASH ;
unary          : MINUS unary | primary ;
primary
    : NUMBER                                     # numberPrimary
    | (TRUE | FALSE)                             # boolPrimary
    | NAME LPAREN (expr (COMMA expr)*)? RPAREN   # callPrimary
    | NAME (DOT NAME)?                           # namePrimary
    | LPAREN expr RPAREN                         # parenPrimary
    ;

// ---------------------------------------------------------------------------------------------
// Tokens. The upper-case keywords come first, PLAY to DURATION, one run: error recovery
// (compiler/syntax/parse.cpp) treats that run as the places it resumes at.

PLAY         : 'PLAY' ;
APPLICABLE   : 'APPLICABLE' ;
ROLES        : 'ROLES' ;
ORDER        : 'ORDER' ;
WEIGHT       : 'WEIGHT' ;
TEAM         : 'TEAM' ;
DEFAULT      : 'DEFAULT' ;
COMM_TIMEOUT : 'COMM_TIMEOUT' ;
LEADER       : 'LEADER' ;
FORBID       : 'FORBID' ;
FIXED        : 'FIXED' ;
COORDINATION : 'COORDINATION' ;
PREDICATE    : 'PREDICATE' ;
HYSTERESIS   : 'HYSTERESIS' ;
HOLD         : 'HOLD' ;
ROLE         : 'ROLE' ;
BEHAVIOR     : 'BEHAVIOR' ;
REGION       : 'REGION' ;
UTILITY      : 'UTILITY' ;
SELECTION    : 'SELECTION' ;
ADAPT        : 'ADAPT' ;
RATE         : 'RATE' ;
BOUNDS       : 'BOUNDS' ;
OUTCOME      : 'OUTCOME' ;
DURATION     : 'DURATION' ;

AND   : 'and' ;
OR    : 'or' ;
NOT   : 'not' ;
TRUE  : 'true' ;
FALSE : 'false' ;

ARROW  : '->' ;
LE     : '<=' ;
GE     : '>=' ;
EQ     : '==' ;
NE     : '!=' ;
LT     : '<' ;
GT     : '>' ;
ASSIGN : '=' ;
BANG   : '!' ;
PLUS   : '+' ;
MINUS  : '-' ;
STAR   : '*' ;
SLASH  : '/' ;
LPAREN : '(' ;
RPAREN : ')' ;
COMMA  : ',' ;
DOT    : '.' ;

NUMBER : [0-9]+ ('.' [0-9]+)? ;
NAME   : [A-Za-z_] [A-Za-z0-9_]* ;

COMMENT    : ('#' | '//') ~[\r\n]* -> skip ;
WHITESPACE : [ \t\r\n\f]+ -> skip ;

// Anything else becomes a token of its own, off the parser's channel: the syntax phase reports
// each one where it stands and the parser reads on as if it were not there, so one stray
// character never costs the diagnostics of the rest of the declaration.
UNEXPECTED_CHAR : . -> channel(HIDDEN) ;
