"""An OpenFAST v5.0.0 input set for a case: the same turbine, wind and dampers as our models.

openfast_io writes the main files (.fst, ElastoDyn, AeroDyn, InflowWind, ServoDyn, StC) and the
AeroDyn blade from values set here; the ElastoDyn blade and tower files are the turbine's own,
copied unchanged (their format is the one v5 reads), and each airfoil file is copied with two
lines changed (linear table lookup, no shape file). What each value matches in our models is
in docs/openfast.md; the choices in brief:
- DOFs of the reduced model: first flap, first edge, tower first fore-aft and side-to-side;
  rotor at the case's fixed speed (generator, drivetrain, yaw, pitch and platform DOFs off).
- The paper's plane rotor: precone and shaft tilt written as 0 (the deck's -2.5 and -5 deg
  are not in our loads).
- AeroDyn quasi-steady BEM: no dynamic inflow, no unsteady aerodynamics, no tower influence,
  tip loss only, drag in both inductions, no skew model, no pitching moment, a straight
  aerodynamic axis (the deck's BlCrvAC, BlSwpAC written 0).
- Blade and nacelle StCs with our masses, springs and dampers; stops at our stroke limits with
  no stop spring (our models flag an excursion beyond the limit but apply no stop force).
"""
from __future__ import annotations

import math
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from turbine.deck import _Deck
from turbine.constants import RPM_TO_RAD_S
from turbine.errors import ModelInputError
from turbine.loads import aero_for

from .channels import ELASTODYN_CHANNELS, SERVODYN_CHANNELS

__all__ = ["OpenFASTDeckOptions", "write_decks", "ROOT_NAME", "PREROLL_S"]

ROOT_NAME = "ccatmd"
"""The .fst and every file it names start with this."""

PREROLL_S = 30.0
"""[s] simulated before the case's t = 0 and not written (TStart): OpenFAST starts from the
undeflected blade at full speed; 30 s is 15 periods of the slowest mode kept (tower, 0.32 Hz
at 1 % damping decays to e^-0.6 of its start: the start-up swing is what the steady statistics
measure, so the pre-roll is checked, docs/openfast.md)."""

GLUE_DT_S = 0.005
"""[s] the glue code's and ElastoDyn's step (RK4 on the edge mode at 1.1 Hz: 180 steps per
period); outputs at the case's dt."""


LIN_AERO = {"frozen": -1, "quasi-steady": 0, "none": 0}
"""AeroDyn's DBEMT_Mod for each linearization: -1 holds the induction at its operating point (the
frozen wake, as our two-way loads), 0 lets the quasi-steady BEM respond; 'none' runs without
AeroDyn (CompAero 0: the structure, gravity and rotation alone)."""


@dataclass(frozen=True)
class OpenFASTDeckOptions:
    preroll_s: float = PREROLL_S
    dt_s: float = GLUE_DT_S
    wind_file: str | None = None      # a .bts beside the .fst (InflowWind full field); None: steady wind
    wind_source: str | None = None    # where that .bts is, when not already in the folder (copied there)
    steady_wind_m_s: float | None = None
    shear_exponent: float = 0.0
    hub_height_m: float = 90.0        # InflowWind's reference height of the power law
    output_dt_s: float | None = None  # [s] output step; None: the case's dt
    blade: str = "elastodyn"          # 'beamdyn': the turbine's BeamDyn deck for the blades (CompElast 2)
    lin_times_s: tuple = ()           # [s] OpenFAST linearizes at these times (and stops at the last); () none
    lin_aero: str = "frozen"          # linearized AeroDyn: 'frozen' induction (DBEMT_Mod -1), 'quasi-steady' (0), 'none'


def _copy_polar(src: Path, dst: Path) -> None:
    """Copy an AeroDyn airfoil file with linear interpolation in the table (as our BEM) and no
    shape-coordinate file (AeroDyn reads it only for aeroacoustics and visualization)."""
    lines = src.read_text(errors="replace").splitlines()
    out = []
    for line in lines:
        f = line.split()
        if len(f) >= 2 and f[1] == "InterpOrd":
            line = f"{1:>11d}   InterpOrd         ! linear lookup, as ccatmd's BEM"
        elif len(f) >= 2 and f[1] == "NumCoords":
            line = f"{0:>11d}   NumCoords         ! no shape file"
        out.append(line)
    dst.write_text("\n".join(out) + "\n")


def _copy_beamdyn(bd, folder: Path) -> str:
    """The turbine's BeamDyn main and blade files, the main one in v5's layout (no pitch-actuator
    section: v5 reads the outputs right after BldFile) and with its output list cut to the tip
    deflections (no nodal outputs): it is otherwise the deck's own."""
    shutil.copyfile(bd.blade_path, folder / Path(bd.blade_path).name)
    lines = Path(bd.path).read_text(errors="replace").splitlines()
    out, skip = [], False
    for line in lines:
        f = line.split()
        if len(f) >= 2 and f[1] == "BldFile":
            line = f'"{Path(bd.blade_path).name}"    BldFile - the blade file, beside this one'
        if "PITCH ACTUATOR" in line.upper() or (len(f) >= 2 and f[1] in ("UsePitchAct", "PitchJ", "PitchK", "PitchC")):
            continue
        if len(f) >= 1 and f[0] == "OutList" and not skip:
            out += [line, '"TipTDxr, TipTDyr, TipTDzr"',
                    'END of OutList section (the word "END" must appear in the first 3 columns of the last OutList line)']
            skip = True
            continue
        if skip:
            continue
        out.append(line)
    name = f"{ROOT_NAME}_BeamDyn.dat"
    (folder / name).write_text("\n".join(out) + "\n")
    return name


def _elastodyn(case, deck: _Deck, opt: OpenFASTDeckOptions) -> dict:
    """ElastoDyn's main file values: the deck's masses and geometry, our DOFs and rotor."""
    raw = lambda k: deck.raw(k)
    num = lambda k: float(raw(k))
    ed = {k: raw(k) for k in (
        "NacCMxn", "NacCMyn", "NacCMzn", "NcIMUxn", "NcIMUyn", "NcIMUzn", "Twr2Shft", "TowerHt", "TowerBsHt",
        "HubMass", "HubIner", "GenIner", "NacMass", "NacYIner", "YawBrMass", "OverHang", "ShftGagL", "HubCM",
        "TipRad", "HubRad", "GBRatio", "GBoxEff", "DTTorSpr", "DTTorDmp")}
    ed.update(Echo=False, Method=3, DT=opt.dt_s,
              FlapDOF1=True, FlapDOF2=False, EdgeDOF=True, PitchDOF=False, TeetDOF=False, DrTrDOF=False,
              GenDOF=False, YawDOF=False, TwFADOF1=True, TwFADOF2=False, TwSSDOF1=True, TwSSDOF2=False,
              PtfmSgDOF=False, PtfmSwDOF=False, PtfmHvDOF=False, PtfmRDOF=False, PtfmPDOF=False, PtfmYDOF=False,
              OoPDefl=0.0, IPDefl=0.0, TeetDefl=0.0, RotSpeed=case.rpm, NacYaw=0.0, TTDspFA=0.0, TTDspSS=0.0,
              PtfmSurge=0.0, PtfmSway=0.0, PtfmHeave=0.0, PtfmRoll=0.0, PtfmPitch=0.0, PtfmYaw=0.0,
              NumBl=3, UndSling=0.0, Delta3=0.0, AzimB1Up=0.0, ShftTilt=0.0,
              PtfmCMxt=0.0, PtfmCMyt=0.0, PtfmCMzt=0.0, PtfmRefxt=0.0, PtfmRefyt=0.0, PtfmRefzt=0.0,
              HubIner_Teeter=0.0, PtfmMass=0.0, PtfmRIner=0.0, PtfmPIner=0.0, PtfmYIner=0.0,
              PtfmXYIner=0.0, PtfmYZIner=0.0, PtfmXZIner=0.0, BldNodes=int(num("BldNodes")),
              TeetMod=0, TeetDmpP=0.0, TeetDmp=0.0, TeetCDmp=0.0, TeetSStP=0.0, TeetHStP=0.0, TeetSSSp=0.0,
              TeetHSSp=0.0, YawFrctMod=0, M_CSmax=0.0, M_FCSmax=0.0, M_MCSmax=0.0, M_CD=0.0, M_FCD=0.0, M_MCD=0.0,
              sig_v=0.0, sig_v2=0.0, OmgCut=0.0, Furling=False, FurlFile="unused",
              TwrNodes=int(num("TwrNodes")), SumPrint=True, OutFile=1, TabDelim=True, OutFmt="ES15.7E2",
              TStart=0.0, DecFact=1, NTwGages=0, TwrGagNd=[0], NBlGages=0, BldGagNd=[0])
    # the paper's plane rotor; the pitch and azimuth of the case (blade 1 up at azimuth 0 in both codes)
    pitch = float(case.meta.get("pitch_deg", 0.0) or 0.0)
    for i in (1, 2, 3):
        ed[f"PreCone({i})"] = 0.0
        ed[f"BlPitch{i}"] = pitch
        ed[f"TipMass({i})"] = 0.0
        ed[f"PBrIner({i})"] = 0.0
        ed[f"BlPIner({i})"] = 0.0
    # azimuth at OpenFAST's t = 0 so that its blade 1 is where ours is at the case's t = 0
    omega = case.rpm * RPM_TO_RAD_S
    ed["Azimuth"] = math.degrees(case.azimuth0_rad - omega * opt.preroll_s) % 360.0
    ed["BldFile1"] = ed["BldFile2"] = ed["BldFile3"] = f"{ROOT_NAME}_ElastoDyn_blade.dat"
    ed["TwrFile"] = f"{ROOT_NAME}_ElastoDyn_tower.dat"
    return ed


def _aerodyn(aero, rho: float) -> tuple[dict, dict]:
    """AeroDyn's main values (quasi-steady BEM as ours) and its straight blade."""
    names = [f"Airfoils/{Path(p.path).name}" for p in _unique_polars(aero)]
    ad = dict(Echo=False, DTAero="default", Wake_Mod=1, TwrPotent=0, TwrShadow=0, TwrAero=False,
              CavitCheck=False, NacelleDrag=False, CompAA=False, AA_InputFile="unused",
              AirDens=rho, KinVisc=1.464e-5, SpdSound=335.0, Patm=103500.0, Pvap=1700.0,
              BEM_Mod=1, Skew_Mod=0, SkewMomCorr=False, SkewRedistr_Mod=0, SkewRedistrFactor="default",
              TipLoss=True, HubLoss=False, TanInd=True, AIDrag=True, TIDrag=True, IndToler="default",
              MaxIter=100, SectAvg=False, SectAvgWeighting=1, SectAvgNPoints=5, SectAvgPsiBwd=-60,
              SectAvgPsiFwd=60, DBEMT_Mod=0, tau1_const=2.0, OLAFInputFileName="unused",
              AoA34=False, UA_Mod=0, FLookup=True, IntegrationMethod=3, UAStartRad=0.0, UAEndRad=1.0,
              AFTabMod=1, InCol_Alfa=1, InCol_Cl=2, InCol_Cd=3, InCol_Cm=4, InCol_Cpmin=0,
              NumAFfiles=len(names), AFNames=names, UseBlCm=False,
              ADBlFile1=f"{ROOT_NAME}_AeroDyn_blade.dat", ADBlFile2=f"{ROOT_NAME}_AeroDyn_blade.dat",
              ADBlFile3=f"{ROOT_NAME}_AeroDyn_blade.dat",
              VolHub=0.0, HubCenBx=0.0, VolNac=0.0, NacCenB=[0.0, 0.0, 0.0], NacArea=[0.0, 0.0, 0.0],
              NacCd=[0.0, 0.0, 0.0], NacDragAC=[0.0, 0.0, 0.0], TFinAero=False, TFinFile="unused",
              NumTwrNds=0, TwrElev=[], TwrDiam=[], TwrCd=[], TwrTI=[], TwrCb=[], TwrCp=[], TwrCa=[],
              SumPrint=False, NBlOuts=0, BlOutNd=["0"], NTwOuts=0, TwOutNd=["0"])
    ids = {Path(p.path).name: k + 1 for k, p in enumerate(_unique_polars(aero))}
    n = aero.span_m.size
    zeros = [0.0] * n
    blade = dict(NumBlNds=n, BlSpn=list(map(float, aero.span_m)), BlCrvAC=zeros, BlSwpAC=zeros, BlCrvAng=zeros,
                 BlTwist=list(map(float, np.degrees(aero.twist_rad))), BlChord=list(map(float, aero.chord_m)),
                 BlAFID=[ids[Path(p.path).name] for p in aero.polars], t_c=zeros, BlCb=zeros, BlCenBn=zeros,
                 BlCenBt=zeros, BlCpn=zeros, BlCpt=zeros, BlCan=zeros, BlCat=zeros, BlCam=zeros)
    return ad, blade


def _unique_polars(aero) -> list:
    seen, out = set(), []
    for p in aero.polars:
        if Path(p.path).name not in seen:
            seen.add(Path(p.path).name)
            out.append(p)
    return out


def _inflow(opt: OpenFASTDeckOptions) -> dict:
    steady = opt.wind_file is None
    return dict(Echo=False, WindType=1 if steady else 3, PropagationDir=0.0, VFlowAng=0.0, VelInterpCubic=False,
                NWindVel=1, WindVxiList=[0.0], WindVyiList=[0.0], WindVziList=[opt.hub_height_m],
                HWindSpeed=opt.steady_wind_m_s or 0.0, RefHt=opt.hub_height_m, PLExp=opt.shear_exponent,
                FileName_Uni="unused", RefHt_Uni=opt.hub_height_m, RefLength=1.0,
                FileName_BTS=opt.wind_file or "unused", FileNameRoot="unused", TowerFile=False,
                FileName_u="unused", FileName_v="unused", FileName_w="unused", nx=2, ny=2, nz=2, dx=1.0,
                dy=1.0, dz=1.0, RefHt_Hawc=opt.hub_height_m, ScaleMethod=0, SFx=1.0, SFy=1.0, SFz=1.0, SigmaFx=0.0,
                SigmaFy=0.0, SigmaFz=0.0, URef=opt.steady_wind_m_s or 1.0, WindProfile=0, PLExp_Hawc=0.0, Z0=0.03,
                XOffset=0.0, SensorType=0, NumPulseGate=0, PulseSpacing=0.0, NumBeam=0, FocalDistanceX=[0.0],
                FocalDistanceY=[0.0], FocalDistanceZ=[0.0], RotorApexOffsetPos=[0.0, 0.0, 0.0], URefLid=0.0,
                MeasurementInterval=0.0, LidRadialVel=False, ConsiderHubMotion=0, SumPrint=False)


def _servodyn(has_dampers: bool) -> dict:
    """No pitch, torque, yaw or brake control (the rotor speed is fixed); the StCs only."""
    sd = {k: 0 for k in ("PCMode", "VSContrl", "HSSBrMode", "YCMode", "AfCmode", "CCmode")}
    sd["GenModel"] = 1           # unused with the generator DOF off, but ServoDyn wants 1, 2 or 3
    sd.update(Echo=False, DT="default", TPCOn=9999.9, GenEff=100.0, GenTiStr=True, GenTiStp=True, SpdGenOn=9999.9,
              TimGenOn=0.0, TimGenOf=9999.9, VS_RtGnSp=9999.9, VS_RtTq=9999.9, VS_Rgn2K=9999.9, VS_SlPc=9999.9,
              SIG_SlPc=9999.9, SIG_SySp=9999.9, SIG_RtTq=9999.9, SIG_PORt=9999.9, TEC_Freq=9999.9, TEC_NPol=0,
              TEC_SRes=9999.9, TEC_RRes=9999.9, TEC_VLL=9999.9, TEC_SLR=9999.9, TEC_RLR=9999.9, TEC_MR=9999.9,
              THSSBrDp=9999.9, HSSBrDT=9999.9, HSSBrTqF=9999.9, TYCOn=9999.9, YawNeut=0.0, YawSpr=0.0, YawDamp=0.0,
              TYawManS=9999.9, YawManRat=2.0, NacYawF=0.0, AfC_Mean=0.0, AfC_Amp=0.0, AfC_Phase=0.0,
              NumBStC=1 if has_dampers else 0, BStCfiles=[f"{ROOT_NAME}_BStC.dat"] if has_dampers else [],
              NumNStC=1 if has_dampers else 0, NStCfiles=[f"{ROOT_NAME}_NStC.dat"] if has_dampers else [],
              NumTStC=0, TStCfiles=[], NumSStC=0, SStCfiles=[],
              DLL_FileName="unused", DLL_InFile="unused", DLL_ProcName="DISCON", DLL_DT="default",
              DLL_Ramp=False, BPCutoff=9999.9, NacYaw_North=0.0, Ptch_Cntrl=0, Ptch_SetPnt=0.0, Ptch_Min=0.0,
              Ptch_Max=0.0, PtchRate_Min=0.0, PtchRate_Max=0.0, Gain_OM=0.0, GenSpd_MinOM=0.0, GenSpd_MaxOM=0.0,
              GenSpd_Dem=0.0, GenTrq_Dem=0.0, GenPwr_Dem=0.0, DLL_NumTrq=0, GenSpd_TLU=[], GenTrq_TLU=[],
              SumPrint=False, OutFile=1, TabDelim=True, OutFmt="ES15.7E2", TStart=0.0)
    for i in (1, 2, 3):
        for k, v in (("PitNeut", 0.0), ("PitSpr", 0.0), ("PitDamp", 0.0), ("TPitManS", 9999.9), ("PitManRat", 2.0),
                     ("BlPitchF", 0.0)):
            sd[f"{k}({i})"] = v
    return sd


def _stc(mass_kg: float, stiffness: float, damping: float, stroke_m: float, position_m: tuple) -> dict:
    """One in-plane (Y) StC: StC_X_M and StC_Z_M 0, because StrucCtrl adds them as inertia even
    with their DOFs off; stops at +- the stroke with no stop spring or damper."""
    from openfast_io.StC_defaults import default_StC_vt
    s = default_StC_vt()
    s.update(Echo=False, StC_DOF_MODE=1, StC_X_DOF=False, StC_Y_DOF=True, StC_Z_DOF=False,
             StC_P_X=position_m[0], StC_P_Y=position_m[1], StC_P_Z=position_m[2],
             StC_Y_PSP=stroke_m, StC_Y_NSP=-stroke_m, StC_X_PSP=stroke_m, StC_X_NSP=-stroke_m,
             StC_Z_PSP=stroke_m, StC_Z_NSP=-stroke_m,
             StC_X_M=0.0, StC_Y_M=mass_kg, StC_Z_M=0.0, StC_Omni_M=0.0, StC_Y_K=stiffness, StC_Y_C=damping,
             StC_X_KS=0.0, StC_Y_KS=0.0, StC_Z_KS=0.0, StC_X_CS=0.0, StC_Y_CS=0.0, StC_Z_CS=0.0,
             StC_CMODE=0, StC_Z_PreLd="none", PrescribedForcesCoord=1, PrescribedForcesFile="unused")
    return s


def _main(case, opt: OpenFASTDeckOptions, rho: float, compute_servo: bool) -> dict:
    t_max = opt.preroll_s + case.duration_s
    # tight coupling with automatic Jacobian updates: with the loose coupling (1) a blade StC on
    # ElastoDyn blades takes 40 % off the mean flap bending at an unchanged rotor thrust (docs/openfast.md)
    fst = dict(Echo=False, AbortLevel="FATAL", TMax=t_max, DT=opt.dt_s, ModCoupling=3, InterpOrder=2, NumCrctn=0,
               RhoInf=1.0, ConvTol=1e-5, MaxConvIter=20, DT_UJac=99999.0, UJacSclFact=1e6, NRotors=1,
               CompElast=1, CompInflow=1, CompAero=2, CompServo=1 if compute_servo else 0, CompSeaSt=0,
               CompHydro=0, CompSub=0, CompMooring=0, CompIce=0, CompSoil=0, MHK=0, MirrorRotor=[False],
               Gravity=9.80665 if case.gravity else 0.0, AirDens=rho, WtrDens=1025.0, KinVisc=1.464e-5,
               SpdSound=335.0, Patm=103500.0, Pvap=1700.0, WtrDpth=0.0, MSL2SWL=0.0,
               EDFile=f"{ROOT_NAME}_ElastoDyn.dat", InflowFile=f"{ROOT_NAME}_InflowWind.dat",
               AeroFile=f"{ROOT_NAME}_AeroDyn.dat", ServoFile=f"{ROOT_NAME}_ServoDyn.dat",
               SeaStFile="unused", HydroFile="unused", SubFile="unused", MooringFile="unused", IceFile="unused",
               SoilFile="unused", SumPrint=True, SttsTime=10.0, ChkptTime=99999.0, DT_Out=opt.output_dt_s or case.dt_s,
               TStart=opt.preroll_s, OutFileFmt=2, TabDelim=True, OutFmt="ES15.7E2", Linearize=False,
               CalcSteady=False, TrimCase=3, TrimTol=0.001, TrimGain=0.01, Twr_Kdmp=0.0, Bld_Kdmp=0.0,
               NLinTimes=2, LinTimes=[30.0, 60.0], LinInputs=1, LinOutputs=1, LinOutJac=False, LinOutMod=False,
               WrVTK=0, VTK_type=2, VTK_fields=False, VTK_fps=15.0)
    for i in (1, 2, 3):
        fst[f"BDBldFile({i})"] = "unused"
    if opt.lin_times_s:
        # states only (no inputs, no outputs): the state matrix is what the modes need
        fst.update(Linearize=True, NLinTimes=len(opt.lin_times_s), LinTimes=[float(x) for x in opt.lin_times_s],
                   LinInputs=0, LinOutputs=0, TMax=float(max(opt.lin_times_s)), CompAero=0 if opt.lin_aero == "none" else 2)
    return fst


class _Writer:
    """openfast_io's writer, told not to rewrite the airfoil files (they are copied, _copy_polar)."""

    def __new__(cls, folder: Path, fst_vt: dict):
        from openfast_io.FAST_writer import InputWriter_OpenFAST

        class Writer(InputWriter_OpenFAST):
            def write_AeroDynPolar(self):
                pass

            def write_AeroDynCoord(self, af_coord):
                pass
        w = Writer()
        w.FAST_runDirectory = str(folder)
        w.FAST_namingOut = ROOT_NAME
        w.fst_vt = fst_vt
        return w


def _check_supported(case) -> None:
    kind = case.devices.kind
    if kind in ("atmd", "ccatmd"):
        raise ModelInputError(f"--device {kind}: OpenFAST drives an active structural controller only from an "
                              "external Bladed-style controller library (StC_CMODE 5), which ccatmd does not build; "
                              "OpenFAST runs --device none or tmd")
    if case.devices.has_dampers and abs(float(case.meta.get("pitch_deg", 0.0) or 0.0)) > 1e-9:
        raise ModelInputError(f"--pitch {case.meta.get('pitch_deg'):g}: a blade StC's axes pitch with the blade root, "
                              "ours stay in the plane of rotation; OpenFAST runs the dampers at --pitch 0")
    n = case.dt_s / GLUE_DT_S
    if abs(n - round(n)) > 1e-9:
        raise ModelInputError(f"--dt {case.dt_s:g}: OpenFAST's output step must be a whole number of its "
                              f"{GLUE_DT_S:g} s step")
    if not case.gravity or not case.damper_gravity:
        raise ModelInputError("OpenFAST runs with gravity on the structure and the dampers (no --no-gravity)")


def write_decks(case, folder, opt: OpenFASTDeckOptions) -> Path:
    """Write the input set of `case` into `folder` (made if missing); returns the .fst path."""
    _check_supported(case)
    tb = case.turbine
    folder = Path(folder)
    (folder / "Airfoils").mkdir(parents=True, exist_ok=True)
    deck = _Deck(tb.deck.path)
    aero = aero_for(tb)
    rho = float(aero.air_density)
    ed = _elastodyn(case, deck, opt)
    ad, ad_blade = _aerodyn(aero, rho)
    if opt.lin_times_s:
        if opt.lin_aero not in LIN_AERO:
            raise ModelInputError(f"lin_aero = {opt.lin_aero!r} is not one of {', '.join(LIN_AERO)}")
        ad["DBEMT_Mod"] = LIN_AERO[opt.lin_aero]
    has_dampers = case.devices.has_dampers
    fst_main = _main(case, opt, rho, compute_servo=True)
    ed_channels = ELASTODYN_CHANNELS
    if opt.blade == "beamdyn":
        if tb.beamdyn is None:
            raise ModelInputError("--blade beamdyn: the turbine has no BeamDyn deck (load it with one)")
        if abs(float(case.meta.get("pitch_deg", 0.0) or 0.0)) > 1e-9:
            raise ModelInputError("--blade beamdyn reads the tip deflections in the blade root frame, which pitches: "
                                  "it takes --pitch 0 only")
        if has_dampers:
            raise ModelInputError("--blade beamdyn: the OpenFAST cases with BeamDyn blades are uncontrolled "
                                  "(--device none)")
        fst_main["CompElast"] = 2
        for i in (1, 2, 3):
            fst_main[f"BDBldFile({i})"] = _copy_beamdyn(tb.beamdyn, folder)
        ed_channels = tuple(c for c in ELASTODYN_CHANNELS if not c.startswith(("OoPDefl", "IPDefl", "Root")))
    elif opt.blade != "elastodyn":
        raise ModelInputError(f"blade = {opt.blade!r} is not one of elastodyn, beamdyn")
    fst_vt = {"Fst": fst_main, "ElastoDyn": ed, "AeroDyn": ad,
              "AeroDynBlade": ad_blade, "InflowWind": _inflow(opt), "ServoDyn": _servodyn(has_dampers),
              "outlist": {"ElastoDyn": {c: True for c in ed_channels}, "AeroDyn": {}, "InflowWind": {},
                          "ServoDyn": {c: True for c in (SERVODYN_CHANNELS if has_dampers else ())}},
              "BStC": [], "NStC": [], "TStC": [], "SStC": []}
    fst_vt["AeroDyn"]["af_data"] = [[{"NumCoords": "0"}] for _ in range(ad["NumAFfiles"])]
    if has_dampers:
        b, n = case.devices.blade[0], case.devices.nacelle
        fst_vt["BStC"] = [_stc(b.mass_kg, b.stiffness_n_m, b.damping_n_s_m, b.stroke_limit_m, (0.0, 0.0, b.location_m))]
        fst_vt["NStC"] = [_stc(n.mass_kg, n.stiffness_n_m, n.damping_n_s_m, n.stroke_limit_m, (0.0, 0.0, 0.0))]
    if opt.wind_file and opt.wind_source:
        if not Path(opt.wind_source).is_file():
            raise ModelInputError(f"wind field {opt.wind_source} does not exist")
        if Path(opt.wind_source).resolve() != (folder / opt.wind_file).resolve():
            shutil.copyfile(opt.wind_source, folder / opt.wind_file)
    blade_src = Path(tb.deck.blades[0].path)
    tower_src = Path(tb.deck.tower.path)
    shutil.copyfile(blade_src, folder / ed["BldFile1"])
    shutil.copyfile(tower_src, folder / ed["TwrFile"])
    for p in _unique_polars(aero):
        _copy_polar(Path(p.path), folder / "Airfoils" / Path(p.path).name)
    w = _Writer(folder, fst_vt)
    w.write_ElastoDyn()
    w.write_InflowWind()
    w.write_AeroDyn()
    w.write_ServoDyn()
    for s, name in zip(fst_vt["BStC"], fst_vt["ServoDyn"]["BStCfiles"]):
        w.write_StC(s, name)
    for s, name in zip(fst_vt["NStC"], fst_vt["ServoDyn"]["NStCfiles"]):
        w.write_StC(s, name)
    w.write_MainInput()
    return folder / f"{ROOT_NAME}.fst"
